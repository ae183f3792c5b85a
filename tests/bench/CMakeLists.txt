# Google Benchmark programs; tests/bench/run_benchmarks.sh runs them all (./run bench).
function(trillium_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINKS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE trillium::warnings ${ARG_LINKS} benchmark::benchmark)
  if(TARGET trillium::gl_context)
    target_link_libraries(${name} PRIVATE trillium::gl_context)
  endif()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endfunction()

trillium_benchmark(bench_basis SOURCES basis_bench.cpp LINKS trillium::basis trillium::test_triple)

# Benchmarks of other parts live in sub-folders (gl/, pipeline/...).
trillium_add_subdirectories()
