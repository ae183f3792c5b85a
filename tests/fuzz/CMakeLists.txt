# libFuzzer targets, built only in the clang sanitizer configuration (TRILLIUM_FUZZ=ON; ./run's
# build_fuzzer makes it in <build>/fuzz). The Release build's ctest runs them for a bounded time
# through fuzz_ctest.cmake (included by tests/format/validate, since this folder is only added
# in the fuzz configuration).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRILLIUM_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()
add_executable(trillium_fuzz_archive fuzz_archive.cpp)
target_link_libraries(trillium_fuzz_archive PRIVATE trillium::warnings trillium_sanitizers trillium::validate)
target_compile_options(trillium_fuzz_archive PRIVATE -fsanitize=fuzzer)
target_link_options(trillium_fuzz_archive PRIVATE -fsanitize=fuzzer)
set_target_properties(trillium_fuzz_archive PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
