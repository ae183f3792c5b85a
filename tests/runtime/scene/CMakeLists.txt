# The analytic test archives (a sphere on a ground plane under a sky and a sun), shared by the
# runtime and player tests, and the resident scene's tests.
add_library(trillium_test_analytic_scene STATIC analytic_scene.cpp)
target_include_directories(trillium_test_analytic_scene PUBLIC "${TRILLIUM_SOURCE_ROOT}")
target_link_libraries(trillium_test_analytic_scene PUBLIC trillium::runtime_scene PRIVATE trillium::warnings)

trillium_test(runtime_scene_tests
  SOURCES resident_scene_test.cpp rotation_lookup_test.cpp default_mode_test.cpp
          weight_texture_test.cpp
          "${TRILLIUM_SOURCE_ROOT}/tests/format/validate/corpus.cpp"
  LINKS trillium::runtime_scene trillium_test_analytic_scene trillium_test_archives
        trillium::validate zstd
  LABELS runtime scene)

# The analytic archives as files (for the player's tests, benchmarks and tests/gpu).
add_executable(trillium_write_test_archives write_test_archives.cpp)
target_link_libraries(trillium_write_test_archives PRIVATE trillium::warnings trillium_test_analytic_scene
  trillium::container trillium::image)
set_target_properties(trillium_write_test_archives PROPERTIES OUTPUT_NAME trillium-write-test-archives
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
