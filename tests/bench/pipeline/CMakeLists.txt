trillium_benchmark(bench_bake SOURCES bake_bench.cpp
  LINKS trillium::visibility trillium_pipeline_import trillium_pipeline_parameterize trillium::scene TBB::tbb)
target_compile_definitions(bench_bake PRIVATE TRILLIUM_SOURCE_DIR="${TRILLIUM_SOURCE_ROOT}")

trillium_benchmark(bench_reference SOURCES reference_bench.cpp
  LINKS trillium::pipeline_reference trillium::scene)
target_compile_definitions(bench_reference PRIVATE TRILLIUM_SOURCE_DIR="${TRILLIUM_SOURCE_ROOT}")

trillium_benchmark(bench_slices SOURCES slices_bench.cpp LINKS trillium::slices)
