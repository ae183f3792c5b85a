trillium_test(pipeline_visibility_tests
  SOURCES visibility_bake_test.cpp
  LINKS trillium::visibility
  LABELS pipeline)
