# trillium::runtime_render: the GL renderer (renderer.h) and the shaders of shaders/render/,
# embedded like the built-in ones.
trillium_library(trillium_runtime_render
  SOURCES
    render_shaders.cpp
    renderer.cpp
  PUBLIC trillium::runtime_cpu trillium::runtime_scene trillium::gpu trillium::gl fmt::fmt)
file(GLOB trillium_render_shader_files CONFIGURE_DEPENDS
  "${TRILLIUM_SOURCE_ROOT}/shaders/render/*.glsl" "${TRILLIUM_SOURCE_ROOT}/shaders/render/*.h")
list(SORT trillium_render_shader_files)
trillium_embed_glsl(trillium_runtime_render FUNCTION render_shader_files NAMESPACE trillium::render
  FILES ${trillium_render_shader_files})
add_library(trillium::runtime_render ALIAS trillium_runtime_render)
