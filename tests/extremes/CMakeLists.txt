# tests/extremes: stability at the extremes (issue 7). Small generated inputs driven through the
# built tools (bake, light, reference, validate) and the CPU evaluator, compared with the
# reference; every case states its tolerance and why. Label: extremes.
add_library(trillium_extremes_harness STATIC harness.cpp)
target_include_directories(trillium_extremes_harness PUBLIC "${TRILLIUM_SOURCE_ROOT}")
target_compile_definitions(trillium_extremes_harness PRIVATE TRILLIUM_BINARY_DIR="${CMAKE_BINARY_DIR}")
target_link_libraries(trillium_extremes_harness
  PUBLIC trillium::metrics trillium::image trillium::runtime_scene
  PRIVATE trillium::warnings trillium::runtime_cpu trillium::scene fmt::fmt)

trillium_test(extremes_mesh_tests SOURCES mesh_input_test.cpp
  LINKS trillium_extremes_harness fmt::fmt LABELS extremes TIMEOUT 240)
trillium_test(extremes_lighting_tests SOURCES lighting_test.cpp
  LINKS trillium_extremes_harness trillium_test_archives trillium::lighting trillium::container
        trillium::image fmt::fmt
  LABELS extremes TIMEOUT 240)
trillium_test(extremes_scene_tests SOURCES scene_test.cpp
  LINKS trillium_extremes_harness fmt::fmt LABELS extremes TIMEOUT 240)
foreach(t extremes_mesh_tests extremes_lighting_tests extremes_scene_tests)
  add_dependencies(${t} trillium_cli trillium_validate)
endforeach()
