trillium_test(format_rotation_grid_tests
  SOURCES rotation_grid_test.cpp
  LINKS trillium::conventions
  LABELS format)
