add_library(trillium_test_reference_scenes STATIC test_scenes.cpp)
target_link_libraries(trillium_test_reference_scenes PUBLIC trillium::import glm::glm
  PRIVATE trillium::warnings)
target_include_directories(trillium_test_reference_scenes PUBLIC "${TRILLIUM_SOURCE_ROOT}")

trillium_test(pipeline_reference_lighting_tests
  SOURCES lighting_test.cpp
  LINKS trillium::pipeline_reference trillium_test_statistics
  LABELS pipeline)

trillium_test(pipeline_reference_sampler_tests
  SOURCES sampler_test.cpp
  LINKS trillium::pipeline_reference
  LABELS pipeline)

trillium_test(pipeline_reference_noise_tests
  SOURCES noise_test.cpp
  LINKS trillium::pipeline_reference trillium_test_reference_scenes
  LABELS pipeline)

trillium_test(pipeline_reference_analytic_tests
  SOURCES analytic_test.cpp
  LINKS trillium::pipeline_reference trillium_test_reference_scenes
  LABELS pipeline)

trillium_test(pipeline_reference_convergence_tests
  SOURCES convergence_test.cpp
  LINKS trillium::pipeline_reference trillium_test_reference_scenes
  LABELS pipeline)

trillium_test(pipeline_reference_golden_tests
  SOURCES golden_test.cpp
  LINKS trillium::pipeline_reference
  LABELS pipeline)

trillium_test(pipeline_reference_cli_tests
  SOURCES cli_test.cpp
  LINKS trillium_test_reference_scenes trillium::image nlohmann_json::nlohmann_json
  LABELS pipeline)
add_dependencies(pipeline_reference_cli_tests trillium_cli)

trillium_test(pipeline_reference_surface_tests
  SOURCES surface_test.cpp
  LINKS trillium::pipeline_reference trillium_test_reference_scenes
  LABELS pipeline)
