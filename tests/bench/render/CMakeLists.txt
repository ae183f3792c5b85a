# Frame time per mode at 1280 x 720 on the GL device found (./run bench runs build/bench/bench_*).
if(TARGET trillium_test_analytic_scene)
  trillium_benchmark(bench_render
    SOURCES render_bench.cpp
    LINKS trillium::runtime_render trillium_test_analytic_scene)
endif()
