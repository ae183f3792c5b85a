# GL renderer vs CPU evaluator on llvmpipe (headless EGL): every mode, budgets, SSAA, streaming,
# and deliberate bugs the metric must catch.
trillium_test(runtime_render_tests
  SOURCES parity_test.cpp
  LINKS trillium::runtime_render trillium_test_analytic_scene
  LABELS runtime render gl)
