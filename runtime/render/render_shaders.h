// The renderer's shader library: the built-in files of shaders/ with those of shaders/render/
// layered over them (embedded at build time, runtime/gl/shader_library.h).
#pragma once

#include <span>

#include "runtime/gl/shader_library.h"

namespace trillium::render {

std::span<const gl::ShaderFile> render_shader_files();  // shaders/render (generated)
const gl::ShaderLibrary& render_shader_library();

}  // namespace trillium::render
