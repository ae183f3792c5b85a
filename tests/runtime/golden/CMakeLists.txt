# The all-frequency preset end to end (bake, light, player) against the independent renderer's
# goldens (tests/data/golden).
trillium_test(runtime_golden_tests
  SOURCES prt_golden_test.cpp
  LINKS trillium::image fmt::fmt nlohmann_json::nlohmann_json
  TIMEOUT 1200
  LABELS runtime golden)
add_dependencies(runtime_golden_tests trillium_cli trillium_player)
