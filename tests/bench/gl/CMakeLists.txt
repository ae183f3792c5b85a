# GLSL triple-product benchmarks on the GL device found (./run bench runs build/bench/bench_*).
file(GLOB trillium_bench_shaders CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl")
list(SORT trillium_bench_shaders)
trillium_benchmark(bench_gl_triple
  SOURCES gl_triple_bench.cpp
  LINKS trillium::gpu trillium::test_triple trillium::runtime_lighting)
trillium_embed_glsl(bench_gl_triple FUNCTION bench_shader_files NAMESPACE trillium::gl::bench
  FILES ${trillium_bench_shaders})
