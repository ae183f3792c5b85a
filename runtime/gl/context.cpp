#include "runtime/gl/context.h"

#include <cstring>
#include <string>

#include "runtime/gl/error.h"

namespace trillium::gl {

Context::~Context() = default;

std::string ContextInfo::summary() const {
  std::string s = renderer + ", OpenGL " + version + ", " + platform;
  if (!device.empty()) s += " (" + device + ")";
  return s;
}

namespace {

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

int gl_int(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

}  // namespace

void Context::initialise(const ContextOptions& options, std::string platform, std::string device) {
  ContextInfo& i = info_;
  i.platform = std::move(platform);
  i.device = std::move(device);
  i.vendor = gl_string(GL_VENDOR);
  i.renderer = gl_string(GL_RENDERER);
  i.version = gl_string(GL_VERSION);
  i.glsl_version = gl_string(GL_SHADING_LANGUAGE_VERSION);
  i.major = gl_int(GL_MAJOR_VERSION);
  i.minor = gl_int(GL_MINOR_VERSION);
  if (i.major * 10 + i.minor < options.major * 10 + options.minor) {
    throw GlError(i.platform + ": context is OpenGL " + i.version + " (" + i.renderer + "), need " +
                  std::to_string(options.major) + "." + std::to_string(options.minor) + " core");
  }
  for (const char* soft : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"}) {
    if (i.renderer.find(soft) != std::string::npos) i.software = true;
  }
  if (options.debug) install_debug_output();
  i.max_compute_invocations = gl_int(GL_MAX_COMPUTE_WORK_GROUP_INVOCATIONS);
  for (GLuint k = 0; k < 3; ++k) {
    glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_SIZE, k, &i.max_compute_group_size[k]);
    glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, k, &i.max_compute_group_count[k]);
  }
  if (i.max_compute_invocations <= 0) {
    throw GlError(i.platform + ": " + i.renderer + " reports no compute shader support");
  }
  i.max_ssbo_bindings = gl_int(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS);
  i.max_compute_ssbo_blocks = gl_int(GL_MAX_COMPUTE_SHADER_STORAGE_BLOCKS);
  i.max_fragment_ssbo_blocks = gl_int(GL_MAX_FRAGMENT_SHADER_STORAGE_BLOCKS);
  GLint64 ssbo_size = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &ssbo_size);
  i.max_ssbo_size = ssbo_size;
  i.max_texture_size = gl_int(GL_MAX_TEXTURE_SIZE);
  i.ssbo_offset_alignment = gl_int(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT);
  i.ubo_offset_alignment = gl_int(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT);
  glGetQueryiv(GL_TIME_ELAPSED, GL_QUERY_COUNTER_BITS, &i.timer_query_bits);
  check("context initialisation");
}

}  // namespace trillium::gl
