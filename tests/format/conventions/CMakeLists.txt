# format/conventions: the header-only conventions (camera, environment mapping, local frame,
# octahedral map; trillium::scene brings the include root and glm) and the rotation and view
# grids of trillium::conventions. One binary per part, as ctest has always listed them.
trillium_test(format_conventions_tests
  SOURCES conventions_test.cpp
  LINKS trillium::scene
  LABELS format)
trillium_test(format_rotation_grid_tests
  SOURCES rotation_grid_test.cpp
  LINKS trillium::conventions
  LABELS format)
trillium_test(format_view_grid_tests SOURCES view_grid_test.cpp LINKS trillium::conventions LABELS format)
