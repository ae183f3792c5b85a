trillium_test(pipeline_subdivide_tests
  SOURCES subdivide_test.cpp
  LINKS trillium::pipeline_subdivide
  LABELS pipeline)
