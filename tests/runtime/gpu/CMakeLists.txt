# GPU-side tests: basis tables and sparse sets in the shared layout, and GLSL vs CPU parity of
# the triple products. Test shaders live in shaders/ here, embedded like the built-in ones.
file(GLOB trillium_gpu_test_shaders CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl")
list(SORT trillium_gpu_test_shaders)

trillium_test(runtime_gpu_tests
  SOURCES basis_tables_test.cpp sparse_set_test.cpp triple_parity_test.cpp
  LINKS trillium::gpu trillium::test_triple
  LABELS runtime gpu)
trillium_embed_glsl(runtime_gpu_tests FUNCTION test_shader_files NAMESPACE trillium::gl::testing
  FILES ${trillium_gpu_test_shaders})
