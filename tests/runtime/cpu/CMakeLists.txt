trillium_test(runtime_cpu_tests
  SOURCES rasterizer_test.cpp evaluator_test.cpp
  LINKS trillium::runtime_cpu trillium::test_triple trillium_test_analytic_scene TBB::tbb
  LABELS runtime cpu)
trillium_test(runtime_light_tree_tests
  SOURCES light_tree_test.cpp
  LINKS trillium::runtime_cpu trillium::lighting TBB::tbb
  LABELS runtime cpu)
trillium_test(runtime_glossy_tests
  SOURCES glossy_test.cpp
  LINKS trillium::runtime_cpu trillium::lighting trillium::slices TBB::tbb
  LABELS runtime cpu)
