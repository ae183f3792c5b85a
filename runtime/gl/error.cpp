#include "runtime/gl/error.h"

#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

namespace trillium::gl {
namespace {

std::mutex g_handler_mutex;
DebugHandler g_handler;  // empty: default

// Messages of the context current on this thread; GL work of one context happens on one thread.
thread_local std::vector<std::string> t_errors;

std::string_view source_name(GLenum s) {
  switch (s) {
    case GL_DEBUG_SOURCE_API:
      return "api";
    case GL_DEBUG_SOURCE_WINDOW_SYSTEM:
      return "window system";
    case GL_DEBUG_SOURCE_SHADER_COMPILER:
      return "shader compiler";
    case GL_DEBUG_SOURCE_THIRD_PARTY:
      return "third party";
    case GL_DEBUG_SOURCE_APPLICATION:
      return "application";
    default:
      return "other";
  }
}

std::string_view type_name(GLenum t) {
  switch (t) {
    case GL_DEBUG_TYPE_ERROR:
      return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR:
      return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR:
      return "undefined behaviour";
    case GL_DEBUG_TYPE_PORTABILITY:
      return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE:
      return "performance";
    case GL_DEBUG_TYPE_MARKER:
      return "marker";
    default:
      return "other";
  }
}

std::string_view severity_name(GLenum s) {
  switch (s) {
    case GL_DEBUG_SEVERITY_HIGH:
      return "high";
    case GL_DEBUG_SEVERITY_MEDIUM:
      return "medium";
    case GL_DEBUG_SEVERITY_LOW:
      return "low";
    default:
      return "notification";
  }
}

void APIENTRY on_debug_message(GLenum source, GLenum type, GLuint id, GLenum severity,
                               GLsizei length, const GLchar* text, const void* /*user*/) {
  // Runs inside the driver: build the message, hand it over, never let an exception out.
  try {
    DebugMessage m{source, type, id, severity,
                   length >= 0 ? std::string(text, static_cast<size_t>(length)) : text};
    DebugHandler handler;
    {
      std::lock_guard lock(g_handler_mutex);
      handler = g_handler;
    }
    if (handler) {
      handler(m);
    } else {
      default_debug_handler(m);
    }
  } catch (...) {
    t_errors.emplace_back("(debug message lost: out of memory)");
  }
}

}  // namespace

bool DebugMessage::is_error() const {
  return type == GL_DEBUG_TYPE_ERROR ||
         (type == GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR && severity == GL_DEBUG_SEVERITY_HIGH);
}

std::string DebugMessage::describe() const {
  std::string s(type_name(type));
  s += " [";
  s += source_name(source);
  s += ", ";
  s += severity_name(severity);
  s += "] ";
  s += text;
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

void set_debug_handler(DebugHandler handler) {
  std::lock_guard lock(g_handler_mutex);
  g_handler = std::move(handler);
}

void default_debug_handler(const DebugMessage& m) {
  if (m.is_error()) {
    t_errors.push_back(m.describe());
  } else if (m.source == GL_DEBUG_SOURCE_SHADER_COMPILER) {
    // Compiler diagnostics come with the info log, which Program reports with file and line
    // mapped back through the includes; the raw copy here would name expanded lines.
  } else if (m.severity != GL_DEBUG_SEVERITY_NOTIFICATION && m.type != GL_DEBUG_TYPE_MARKER &&
             m.type != GL_DEBUG_TYPE_PUSH_GROUP && m.type != GL_DEBUG_TYPE_POP_GROUP) {
    std::fprintf(stderr, "gl: %s\n", m.describe().c_str());
  }
}

void install_debug_output() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(on_debug_message, nullptr);
  glDebugMessageControl(GL_DONT_CARE, GL_DONT_CARE, GL_DONT_CARE, 0, nullptr, GL_TRUE);
  check("install_debug_output");
}

std::string_view error_name(GLenum code) {
  switch (code) {
    case GL_NO_ERROR:
      return "GL_NO_ERROR";
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    case GL_CONTEXT_LOST:
      return "GL_CONTEXT_LOST";
    default:
      return "GL error";
  }
}

std::string take_errors() {
  std::string text;
  for (const std::string& e : t_errors) {
    if (!text.empty()) text += "; ";
    text += e;
  }
  t_errors.clear();
  // glGetError keeps one flag per error kind; drain them all. The debug messages describe the
  // same failures in more detail, so the bare codes are added only when nothing was recorded.
  std::string codes;
  for (int guard = 0; guard < 16; ++guard) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    if (!codes.empty()) codes += ", ";
    codes += error_name(e);
    if (e == GL_CONTEXT_LOST) break;
  }
  if (text.empty()) text = codes;
  return text;
}

void check(std::string_view where) {
  std::string text = take_errors();
  if (!text.empty()) throw GlError(std::string(where) + ": " + text);
}

}  // namespace trillium::gl
