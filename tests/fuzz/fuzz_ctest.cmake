# Registers the bounded fuzz runs in the Release build's ctest (./run test): the seed generator is
# built here, the fuzzer binaries come from the sanitizer build in TRILLIUM_FUZZ_BUILD_DIR. Each
# run starts from the generated seeds plus the checked-in corpus of its fuzzer
# (tests/fuzz/corpus/<name>) and uses the extension's dictionary (tests/fuzz/trillium.dict).
set(TRILLIUM_FUZZ_BUILD_DIR "${CMAKE_BINARY_DIR}/fuzz" CACHE PATH
    "Build folder of the clang TRILLIUM_FUZZ=ON configuration whose fuzzers ctest runs")
set(TRILLIUM_FUZZ_SECONDS 60 CACHE STRING "Seconds of each ctest fuzz run")

add_executable(trillium_fuzz_seeds
  "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/make_seeds.cpp"
  "${TRILLIUM_SOURCE_ROOT}/tests/format/validate/corpus.cpp")
# corpus.cpp writes a zstd frame without a content size (libzstd directly).
target_link_libraries(trillium_fuzz_seeds PRIVATE trillium::warnings trillium_test_archives zstd)
set_target_properties(trillium_fuzz_seeds PROPERTIES OUTPUT_NAME trillium-fuzz-seeds
                      RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")

foreach(name archive player)
  add_test(NAME fuzz_${name}
    COMMAND "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/run_fuzzer.sh"
            "${TRILLIUM_FUZZ_BUILD_DIR}/bin/trillium_fuzz_${name}"
            "$<TARGET_FILE:trillium_fuzz_seeds>" "${CMAKE_BINARY_DIR}/tests/fuzz_${name}"
            "${TRILLIUM_FUZZ_SECONDS}" "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/corpus/${name}"
            "${TRILLIUM_SOURCE_ROOT}/tests/fuzz/trillium.dict")
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 600 LABELS "fuzz" SKIP_RETURN_CODE 77)
endforeach()
