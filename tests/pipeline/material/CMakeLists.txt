trillium_test(pipeline_material_tests
  SOURCES material_test.cpp
  LINKS trillium::pipeline_material
  LABELS pipeline)
