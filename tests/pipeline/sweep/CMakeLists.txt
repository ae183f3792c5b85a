# pipeline/sweep: unit tests (SH baseline, grid files, Pareto front, writers, plots), the player's
# --cpu flag the sweep times, and the end-to-end `sweep_quick` (the --quick grid on a generated
# sphere-box; about 2 minutes on 2 cores).
trillium_test(pipeline_sweep_tests
  SOURCES sh_test.cpp grid_test.cpp results_test.cpp mask_test.cpp
  LINKS trillium::sweep trillium::image
  LABELS pipeline sweep)

if(TARGET trillium_player AND TARGET trillium::runtime_cpu)
  trillium_test(pipeline_sweep_player_cpu_tests
    SOURCES player_cpu_test.cpp
    LINKS trillium::image trillium::runtime_cpu nlohmann_json::nlohmann_json
    LABELS pipeline sweep samples)
  add_dependencies(pipeline_sweep_player_cpu_tests trillium_player trillium_write_test_archives)
  target_compile_definitions(pipeline_sweep_player_cpu_tests PRIVATE
    TRILLIUM_PLAYER="$<TARGET_FILE:trillium_player>"
    TRILLIUM_WRITE_ARCHIVES="$<TARGET_FILE:trillium_write_test_archives>")

  # One ctest (not discovered per case) so it is named as the issue asks.
  add_executable(sweep_quick_test sweep_quick_test.cpp)
  target_link_libraries(sweep_quick_test PRIVATE trillium::warnings trillium::sweep trillium::image
    nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  target_compile_definitions(sweep_quick_test PRIVATE TRILLIUM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_include_directories(sweep_quick_test PRIVATE "${TRILLIUM_SOURCE_ROOT}")
  set_target_properties(sweep_quick_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  add_dependencies(sweep_quick_test trillium_cli trillium_player)
  add_test(NAME sweep_quick COMMAND sweep_quick_test)
  set_tests_properties(sweep_quick PROPERTIES TIMEOUT 600 LABELS "pipeline;sweep")
endif()
