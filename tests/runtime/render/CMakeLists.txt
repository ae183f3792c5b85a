# GL renderer vs CPU evaluator on llvmpipe (headless EGL): every mode, budgets, SSAA, streaming,
# and deliberate bugs the metric must catch; and render_layout.h as GLSL reads it. Test shaders
# live in shaders/ here, embedded like the built-in ones.
file(GLOB trillium_render_test_shaders CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl")
list(SORT trillium_render_test_shaders)

trillium_test(runtime_render_tests
  SOURCES parity_test.cpp render_layout_test.cpp
  LINKS trillium::runtime_render trillium_test_analytic_scene
  LABELS runtime render gl)
trillium_embed_glsl(runtime_render_tests FUNCTION render_test_shader_files
  NAMESPACE trillium::gl::testing FILES ${trillium_render_test_shaders})
