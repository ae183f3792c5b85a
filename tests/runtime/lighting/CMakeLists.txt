file(GLOB trillium_lighting_test_shaders CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/shaders/*.glsl")
list(SORT trillium_lighting_test_shaders)

trillium_test(runtime_lighting_tests
  SOURCES octahedral_map_test.cpp octahedral_gpu_test.cpp light_split_test.cpp
  LINKS trillium::runtime_lighting trillium::gpu
  LABELS runtime lighting)
trillium_embed_glsl(runtime_lighting_tests FUNCTION lighting_test_shader_files
  NAMESPACE trillium::gl::testing FILES ${trillium_lighting_test_shaders})
