# The player's tests: headless renders of generated archives (outputs, flags, errors) and the
# window under Xvfb (a screenshot that is not empty).
find_program(TRILLIUM_XVFB_RUN xvfb-run)
trillium_test(player_tests
  SOURCES player_test.cpp "${TRILLIUM_SOURCE_ROOT}/tests/format/validate/corpus.cpp"
  LINKS trillium::image trillium::runtime_cpu nlohmann_json::nlohmann_json trillium_test_archives
        trillium::validate zstd
  LABELS samples player)
add_dependencies(player_tests trillium_player trillium_write_test_archives)
target_compile_definitions(player_tests PRIVATE
  TRILLIUM_PLAYER="$<TARGET_FILE:trillium_player>"
  TRILLIUM_WRITE_ARCHIVES="$<TARGET_FILE:trillium_write_test_archives>"
  TRILLIUM_XVFB_RUN="${TRILLIUM_XVFB_RUN}")
