#include "runtime/gl/program.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <glm/gtc/type_ptr.hpp>

namespace trillium::gl {
namespace {

std::string info_log(GLuint object, bool is_program) {
  GLint length = 0;
  if (is_program) {
    glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length);
  } else {
    glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
  }
  if (length <= 1) return "";
  std::string log(static_cast<size_t>(length), '\0');
  if (is_program) {
    glGetProgramInfoLog(object, length, nullptr, log.data());
  } else {
    glGetShaderInfoLog(object, length, nullptr, log.data());
  }
  while (!log.empty() && (log.back() == '\0' || log.back() == '\n')) log.pop_back();
  return log;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

const char* stage_name(GLenum stage) {
  switch (stage) {
    case GL_COMPUTE_SHADER:
      return "compute";
    case GL_VERTEX_SHADER:
      return "vertex";
    case GL_FRAGMENT_SHADER:
      return "fragment";
    case GL_GEOMETRY_SHADER:
      return "geometry";
    default:
      return "shader";
  }
}

bool print_warnings() {
  const char* v = std::getenv("TRILLIUM_GL_SHADER_WARNINGS");
  return v && *v == '1';
}

}  // namespace

GLuint compile_shader(GLenum stage, const ExpandedSource& source) {
  const GLuint s = glCreateShader(stage);
  const char* text = source.text.c_str();
  const GLint length = static_cast<GLint>(source.text.size());
  glShaderSource(s, 1, &text, &length);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  const std::string log = info_log(s, false);
  if (!ok) {
    glDeleteShader(s);
    // A failed compile is reported here, with the mapped log; the debug output's copy of the
    // same failure (the shader-compiler source) is dropped.
    take_errors();
    auto messages = lines_of(source.translate_log(log));
    std::string what = source.main + " (" + stage_name(stage) + "): compile failed:";
    for (const std::string& m : messages) what += "\n" + m;
    throw ShaderError(what, std::move(messages));
  }
  if (!log.empty() && print_warnings()) {
    std::fprintf(stderr, "%s: %s\n", source.main.c_str(), source.translate_log(log).c_str());
  }
  check(std::string("compiling ") + source.main);
  return s;
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Program::Program(Program&& o) noexcept
    : id_(o.id_), name_(std::move(o.name_)), locations_(std::move(o.locations_)) {
  o.id_ = 0;
}

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteProgram(id_);
    id_ = o.id_;
    name_ = std::move(o.name_);
    locations_ = std::move(o.locations_);
    o.id_ = 0;
  }
  return *this;
}

Program Program::link(std::string name, std::span<const GLuint> shaders) {
  Program p;
  p.name_ = std::move(name);
  p.id_ = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(p.id_, s);
  glLinkProgram(p.id_);
  for (GLuint s : shaders) {
    glDetachShader(p.id_, s);
    glDeleteShader(s);
  }
  GLint ok = 0;
  glGetProgramiv(p.id_, GL_LINK_STATUS, &ok);
  const std::string log = info_log(p.id_, true);
  if (!ok) {
    auto messages = lines_of(log);
    std::string what = p.name_ + ": link failed:";
    for (const std::string& m : messages) what += "\n" + m;
    take_errors();
    throw ShaderError(what, std::move(messages));
  }
  if (!log.empty() && print_warnings()) {
    std::fprintf(stderr, "%s: link: %s\n", p.name_.c_str(), log.c_str());
  }
  check("linking " + p.name_);
  return p;
}

Program Program::compute(const ShaderLibrary& lib, std::string_view file,
                         std::span<const Define> defines) {
  const GLuint shaders[] = {compile_shader(GL_COMPUTE_SHADER, lib.expand(file, defines))};
  return link(std::string(file), shaders);
}

Program Program::graphics(const ShaderLibrary& lib, std::string_view vertex,
                          std::string_view fragment, std::span<const Define> defines) {
  const GLuint vs = compile_shader(GL_VERTEX_SHADER, lib.expand(vertex, defines));
  GLuint fs = 0;
  try {
    fs = compile_shader(GL_FRAGMENT_SHADER, lib.expand(fragment, defines));
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint shaders[] = {vs, fs};
  return link(std::string(vertex) + " + " + std::string(fragment), shaders);
}

void Program::use() const {
  glUseProgram(id_);
}

GLint Program::uniform_location(std::string_view name) const {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  const GLint loc = glGetUniformLocation(id_, std::string(name).c_str());
  locations_.emplace(std::string(name), loc);
  return loc;
}

void Program::set(std::string_view n, int v) const {
  glProgramUniform1i(id_, uniform_location(n), v);
}
void Program::set(std::string_view n, uint32_t v) const {
  glProgramUniform1ui(id_, uniform_location(n), v);
}
void Program::set(std::string_view n, float v) const {
  glProgramUniform1f(id_, uniform_location(n), v);
}
void Program::set(std::string_view n, const glm::vec2& v) const {
  glProgramUniform2fv(id_, uniform_location(n), 1, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::vec3& v) const {
  glProgramUniform3fv(id_, uniform_location(n), 1, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::vec4& v) const {
  glProgramUniform4fv(id_, uniform_location(n), 1, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::uvec2& v) const {
  glProgramUniform2uiv(id_, uniform_location(n), 1, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::uvec4& v) const {
  glProgramUniform4uiv(id_, uniform_location(n), 1, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::mat3& v) const {
  glProgramUniformMatrix3fv(id_, uniform_location(n), 1, GL_FALSE, glm::value_ptr(v));
}
void Program::set(std::string_view n, const glm::mat4& v) const {
  glProgramUniformMatrix4fv(id_, uniform_location(n), 1, GL_FALSE, glm::value_ptr(v));
}

std::array<int, 3> Program::local_size() const {
  GLint s[3] = {0, 0, 0};
  glGetProgramiv(id_, GL_COMPUTE_WORK_GROUP_SIZE, s);
  check("local_size of " + name_);
  return {s[0], s[1], s[2]};
}

void Program::dispatch(uint32_t x, uint32_t y, uint32_t z) const {
  glUseProgram(id_);
  glDispatchCompute(x, y, z);
  check("dispatch of " + name_);
}

}  // namespace trillium::gl
