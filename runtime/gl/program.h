// Shader programs built from a ShaderLibrary (compute, or vertex + fragment).
//
// Compile and link failures throw ShaderError, whose what() is
//   "<program>: compile failed:\n<file>:<line>: <message>\n..."
// with the driver's line numbers mapped back through the includes (shader_library.h). Driver
// warnings of a successful compile are dropped unless TRILLIUM_GL_SHADER_WARNINGS=1 is set.
// Uniform setters look names up once and cache the location; a name the linker removed is
// ignored (as glUniform* with location -1 would), so optional uniforms need no special case.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "runtime/gl/error.h"
#include "runtime/gl/shader_library.h"

namespace trillium::gl {

class ShaderError : public GlError {
 public:
  ShaderError(const std::string& what, std::vector<std::string> messages)
      : GlError(what), messages_(std::move(messages)) {}
  // The mapped log lines ("<file>:<line>: <message>").
  const std::vector<std::string>& messages() const { return messages_; }

 private:
  std::vector<std::string> messages_;
};

class Program {
 public:
  Program() = default;
  ~Program();
  Program(Program&& o) noexcept;
  Program& operator=(Program&& o) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  static Program compute(const ShaderLibrary& lib, std::string_view file,
                         std::span<const Define> defines = {});
  static Program graphics(const ShaderLibrary& lib, std::string_view vertex,
                          std::string_view fragment, std::span<const Define> defines = {});

  GLuint id() const { return id_; }
  const std::string& name() const { return name_; }
  void use() const;
  // -1 when the program has no such active uniform.
  GLint uniform_location(std::string_view name) const;

  void set(std::string_view name, int v) const;
  void set(std::string_view name, uint32_t v) const;
  void set(std::string_view name, float v) const;
  void set(std::string_view name, const glm::vec2& v) const;
  void set(std::string_view name, const glm::vec3& v) const;
  void set(std::string_view name, const glm::vec4& v) const;
  void set(std::string_view name, const glm::uvec2& v) const;
  void set(std::string_view name, const glm::uvec4& v) const;
  void set(std::string_view name, const glm::mat3& v) const;
  void set(std::string_view name, const glm::mat4& v) const;

  // Compute programs: the work group size declared by the shader.
  std::array<int, 3> local_size() const;
  // use() + glDispatchCompute + check().
  void dispatch(uint32_t groups_x, uint32_t groups_y = 1, uint32_t groups_z = 1) const;

 private:
  static Program link(std::string name, std::span<const GLuint> shaders);

  GLuint id_ = 0;
  std::string name_;
  mutable std::map<std::string, GLint, std::less<>> locations_;
};

// Compiles one stage; throws ShaderError with the mapped log on failure.
GLuint compile_shader(GLenum stage, const ExpandedSource& source);

}  // namespace trillium::gl
