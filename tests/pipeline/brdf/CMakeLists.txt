add_library(trillium_test_statistics STATIC statistics.cpp models.cpp)
target_link_libraries(trillium_test_statistics PUBLIC trillium::pipeline_brdf glm::glm
  PRIVATE trillium::warnings)
target_include_directories(trillium_test_statistics PUBLIC "${TRILLIUM_SOURCE_ROOT}")

trillium_test(pipeline_brdf_chi2_tests
  SOURCES chi2_test.cpp
  LINKS trillium_test_statistics
  LABELS pipeline)

trillium_test(pipeline_brdf_tests
  SOURCES properties_test.cpp energy_test.cpp
  LINKS trillium_test_statistics
  LABELS pipeline)
