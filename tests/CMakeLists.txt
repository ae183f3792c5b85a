# tests/ mirrors the source folders. Every test is a GoogleTest binary registered with ctest.
include(GoogleTest)

# trillium_test(NAME <name> SOURCES ... LINKS ... [LABELS ...])
function(trillium_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LINKS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE trillium::warnings ${ARG_LINKS} GTest::gtest GTest::gtest_main)
  if(TARGET trillium::gl_context)  # the GL tests' contexts (tests/runtime/gl/gl_test_context.h)
    target_link_libraries(${name} PRIVATE trillium::gl_context)
  endif()
  target_compile_definitions(${name} PRIVATE
    TRILLIUM_SOURCE_DIR="${TRILLIUM_SOURCE_ROOT}" TRILLIUM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  # A list of labels must reach set_tests_properties as one escaped argument.
  string(REPLACE ";" "\\;" labels "${ARG_LABELS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${labels}")
endfunction()

# Synthetic archives shared by the container, validator, player and fuzzer tests (the fuzz
# configuration builds them too: tests/fuzz).
add_library(trillium_test_archives STATIC format/container/synthetic_archive.cpp)
target_include_directories(trillium_test_archives PUBLIC "${TRILLIUM_SOURCE_ROOT}")
target_link_libraries(trillium_test_archives PUBLIC trillium::container trillium::basis
                      PRIVATE trillium::warnings)
add_subdirectory(support)

if(TRILLIUM_BUILD_TESTS)
  add_subdirectory(layering)  # pipeline -> format <- runtime, on this build's target graph
  add_subdirectory(format)
  if(TRILLIUM_BUILD_RUNTIME)
    add_subdirectory(runtime)
  endif()
  if(TRILLIUM_BUILD_PIPELINE)
    add_subdirectory(pipeline)
  endif()
  if(TRILLIUM_BUILD_SAMPLES AND TRILLIUM_BUILD_RUNTIME AND TRILLIUM_BUILD_PIPELINE)
    add_subdirectory(samples)
  endif()
  if(TRILLIUM_BUILD_RUNTIME AND TRILLIUM_BUILD_PIPELINE)
    add_subdirectory(extremes)  # issue 7: drives the tools and the CPU evaluator
    add_subdirectory(install)   # cmake --install, and projects that use only the package
  endif()
endif()
if(TRILLIUM_FUZZ)
  add_subdirectory(fuzz)
endif()
if(TRILLIUM_BUILD_BENCHMARKS AND NOT TRILLIUM_FUZZ)
  add_subdirectory(bench)
endif()
