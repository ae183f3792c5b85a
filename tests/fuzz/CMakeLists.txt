# libFuzzer targets, built only in the clang sanitizer configuration (TRILLIUM_FUZZ=ON; ./run's
# build_fuzzer makes it in <build>/fuzz). The Release build's ctest runs them for a bounded time
# through fuzz_ctest.cmake (included by tests/format/validate, since this folder is only added
# in the fuzz configuration).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRILLIUM_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

function(trillium_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE trillium::warnings trillium_sanitizers ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()

# The reader and the validator.
trillium_fuzzer(trillium_fuzz_archive fuzz_archive.cpp trillium::validate)
# The player's load path: the resident-scene build and CPU-evaluator frames (needs the runtime's
# libraries: the fuzz configuration is made with TRILLIUM_BUILD_RUNTIME=ON).
if(TRILLIUM_BUILD_RUNTIME)
  trillium_fuzzer(trillium_fuzz_player fuzz_player.cpp trillium::runtime_cpu trillium_test_archives)
endif()
