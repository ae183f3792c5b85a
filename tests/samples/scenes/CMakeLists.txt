# samples/scenes: every committed scene parses, imports and renders one tiny reference frame with
# the real assets, which the test first puts into the build tree with samples/assets.sh (the
# Debian packages come from ./run setup; a missing package fails the test).
trillium_test(samples_scenes_tests
  SOURCES scenes_test.cpp
  LINKS trillium::pipeline_reference trillium::lighting trillium::import trillium::scene
        trillium::image nlohmann_json::nlohmann_json
  LABELS samples)
add_dependencies(samples_scenes_tests trillium_cli)

# tiles-city end to end (bake, light, player) against `trillium reference` under its own map and
# under sunset.exr: the textured 10-lobe floor and the glossy bunny (issue 16).
trillium_test(samples_tiles_city_tests
  SOURCES tiles_city_test.cpp
  LINKS trillium::image fmt::fmt nlohmann_json::nlohmann_json
  TIMEOUT 1800
  LABELS samples golden)
add_dependencies(samples_tiles_city_tests trillium_cli trillium_player)

# A normal-mapped metal floor reflecting the bunny under sunset.exr, end to end against
# `trillium reference` (issue 16).
trillium_test(samples_normal_map_tests
  SOURCES normal_map_test.cpp
  LINKS trillium::image fmt::fmt nlohmann_json::nlohmann_json
  TIMEOUT 900
  LABELS samples golden)
add_dependencies(samples_normal_map_tests trillium_cli trillium_player)
