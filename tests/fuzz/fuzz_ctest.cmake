# Registers the bounded fuzz run in the Release build's ctest (./run test): the seed generator is
# built here, the fuzzer binary comes from the sanitizer build in TRILLIUM_FUZZ_BUILD_DIR.
set(TRILLIUM_FUZZ_BUILD_DIR "${CMAKE_BINARY_DIR}/fuzz" CACHE PATH
    "Build folder of the clang TRILLIUM_FUZZ=ON configuration whose fuzzers ctest runs")
set(TRILLIUM_FUZZ_SECONDS 60 CACHE STRING "Seconds of the ctest fuzz run")

add_executable(trillium_fuzz_seeds
  "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/make_seeds.cpp"
  "${TRILLIUM_SOURCE_ROOT}/tests/format/validate/corpus.cpp")
# corpus.cpp writes a zstd frame without a content size (libzstd directly).
target_link_libraries(trillium_fuzz_seeds PRIVATE trillium::warnings trillium_test_archives zstd)
set_target_properties(trillium_fuzz_seeds PROPERTIES OUTPUT_NAME trillium-fuzz-seeds
                      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

add_test(NAME fuzz_archive
  COMMAND "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/run_fuzzer.sh"
          "${TRILLIUM_FUZZ_BUILD_DIR}/bin/trillium_fuzz_archive"
          "$<TARGET_FILE:trillium_fuzz_seeds>" "${CMAKE_BINARY_DIR}/tests/fuzz_archive"
          "${TRILLIUM_FUZZ_SECONDS}")
set_tests_properties(fuzz_archive PROPERTIES TIMEOUT 600 LABELS "fuzz" SKIP_RETURN_CODE 77)
