# The embedding API on llvmpipe (headless EGL): matrix cameras, the depth composite in both
# depth conventions, the environment behind the caller's scene, the caller's GL state.
trillium_test(runtime_embed_tests
  SOURCES view_test.cpp
  LINKS trillium::runtime_embed trillium_test_analytic_scene
  LABELS runtime embed gl)
