# trillium::gl: the OpenGL 4.5 layer: error routing, shader programs from the embedded shaders/
# folder, buffers, textures, streaming uploads, timers and readback. trillium::gl_context: the
# contexts (EGL headless, GLFW windows).

# trillium_embed_glsl(<target> FUNCTION <name> [NAMESPACE <ns>] FILES <absolute paths...>)
# Adds to <target> a generated .cpp defining std::span<const trillium::gl::ShaderFile>
# <ns>::<name>() with the files' text (runtime/gl/shader_library.h), regenerated when a file
# changes. Tests use it for their own shader folders.
function(trillium_embed_glsl target)
  cmake_parse_arguments(ARG "" "FUNCTION;NAMESPACE" "FILES" ${ARGN})
  if(NOT ARG_NAMESPACE)
    set(ARG_NAMESPACE "trillium::gl")
  endif()
  set(script "${TRILLIUM_SOURCE_ROOT}/runtime/gl/embed_glsl.cmake")
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${target}_${ARG_FUNCTION}.cpp")
  string(REPLACE ";" "|" files_arg "${ARG_FILES}")
  add_custom_command(OUTPUT "${out}"
    COMMAND "${CMAKE_COMMAND}" "-DOUTPUT=${out}" "-DFUNCTION=${ARG_FUNCTION}"
            "-DNAMESPACE=${ARG_NAMESPACE}" "-DFILES=${files_arg}" -P "${script}"
    DEPENDS ${ARG_FILES} "${script}"
    COMMENT "Embedding GLSL sources into ${target}"
    VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()

# The GL layer proper works on whatever context is current: no window system in it, so the
# renderer and the embedding API (runtime/embed) link no GLFW and no EGL.
trillium_library(trillium_runtime_gl
  SOURCES
    error.cpp
    shader_library.cpp
    program.cpp
    resources.cpp
    upload_ring.cpp
    gpu_timer.cpp
    readback.cpp
  PUBLIC OpenGL::OpenGL glm::glm Threads::Threads trillium::image)

# Every shader and shared C++/GLSL header of shaders/, embedded (see shader_library.h).
file(GLOB trillium_shader_files CONFIGURE_DEPENDS
  "${TRILLIUM_SOURCE_ROOT}/shaders/*.glsl" "${TRILLIUM_SOURCE_ROOT}/shaders/*.h")
list(SORT trillium_shader_files)
trillium_embed_glsl(trillium_runtime_gl FUNCTION builtin_shader_files FILES ${trillium_shader_files})

add_library(trillium::gl ALIAS trillium_runtime_gl)

# trillium::gl_context: the contexts Trillium's own programs create (context.h: EGL headless,
# GLFW windows), for the player, the tools' GL checks and the tests.
trillium_library(trillium_runtime_gl_context
  SOURCES
    context.cpp
    egl_context.cpp
    glfw_context.cpp
  PUBLIC trillium::gl glfw
  PRIVATE OpenGL::EGL)
add_library(trillium::gl_context ALIAS trillium_runtime_gl_context)
