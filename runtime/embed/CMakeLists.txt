# trillium::runtime_embed: the embedding API (trillium_view.h): archives drawn into the caller's
# framebuffer, with the caller's matrices and depth, on the caller's GL 4.5 context. Links the
# renderer and the core GL layer only: no GLFW, no EGL (the caller owns the context).
trillium_library(trillium_runtime_embed
  SOURCES
    camera.cpp
    trillium_view.cpp
  PUBLIC trillium::runtime_render trillium::runtime_scene glm::glm
  PRIVATE fmt::fmt)
add_library(trillium::runtime_embed ALIAS trillium_runtime_embed)
