#include "runtime/render/render_shaders.h"

namespace trillium::render {

const gl::ShaderLibrary& render_shader_library() {
  static const gl::ShaderLibrary lib = [] {
    gl::ShaderLibrary l = gl::ShaderLibrary::builtin();
    l.add(render_shader_files());
    return l;
  }();
  return lib;
}

}  // namespace trillium::render
