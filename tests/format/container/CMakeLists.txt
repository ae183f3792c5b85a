# Khronos' glTF-Validator, as ./run setup installs it (npm gltf-validator in the build tree).
set(TRILLIUM_GLTF_VALIDATOR_DIR "${CMAKE_BINARY_DIR}/tools/gltf-validator" CACHE PATH
    "Folder whose node_modules holds the npm gltf-validator package (tests fail without it)")

trillium_test(format_container_tests
  SOURCES
    archive_round_trip_test.cpp
    atomic_write_test.cpp
    buffer_codec_test.cpp
    coefficient_set_test.cpp
    draco_codec_test.cpp
    gltf_validator_test.cpp
    half_float_test.cpp
    json_schema_test.cpp
    schema_files_test.cpp
    streaming_test.cpp
  LINKS trillium_test_archives trillium::container trillium::validate zstd
  LABELS format)
target_compile_definitions(format_container_tests PRIVATE
  TRILLIUM_GLTF_VALIDATOR_DIR="${TRILLIUM_GLTF_VALIDATOR_DIR}")

# Its own binary: it replaces the global operator new to measure peak heap use.
trillium_test(format_container_limits_tests
  SOURCES limits_test.cpp
  LINKS trillium_test_archives trillium::validate
  LABELS format)

# The size table of the closing note (not a test).
trillium_executable(trillium_archive_report OUTPUT_NAME trillium-archive-report
  SOURCES archive_report.cpp
  LINKS trillium_test_archives CLI11::CLI11)
