# trillium::gl: the OpenGL 4.5 context layer (EGL headless, GLFW windows), error routing,
# shader programs from the embedded shaders/ folder, buffers, textures, streaming uploads,
# timers and readback.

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

trillium_library(trillium_runtime_gl
  SOURCES
    error.cpp
    context.cpp
    egl_context.cpp
    glfw_context.cpp
    shader_library.cpp
    program.cpp
    resources.cpp
    upload_ring.cpp
    gpu_timer.cpp
    readback.cpp
  PUBLIC OpenGL::OpenGL glm::glm glfw Threads::Threads trillium::image
  PRIVATE OpenGL::EGL)

# Every shader and shared C++/GLSL header of shaders/, embedded (see shader_library.h).
file(GLOB trillium_shader_files CONFIGURE_DEPENDS
  "${TRILLIUM_SOURCE_ROOT}/shaders/*.glsl" "${TRILLIUM_SOURCE_ROOT}/shaders/*.h")
list(SORT trillium_shader_files)
trillium_embed_glsl(trillium_runtime_gl FUNCTION builtin_shader_files FILES ${trillium_shader_files})

add_library(trillium::gl ALIAS trillium_runtime_gl)
