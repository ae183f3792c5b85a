trillium_test(format_validate_tests
  SOURCES corpus.cpp corpus_test.cpp validator_test.cpp
  LINKS trillium_test_archives trillium::validate zstd
  LABELS format)
target_compile_definitions(format_validate_tests PRIVATE
  TRILLIUM_VALIDATE_TOOL="$<TARGET_FILE:trillium_validate>")
add_dependencies(format_validate_tests trillium_validate)

# The bounded libFuzzer run of the sanitizer build (tests/fuzz/), registered in this build's ctest.
include("${TRILLIUM_SOURCE_ROOT}/tests/fuzz/fuzz_ctest.cmake")
