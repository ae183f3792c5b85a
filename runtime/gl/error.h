// One error path for every OpenGL call Trillium makes.
//
// Every context is created with debug output (KHR_debug, core in 4.3) enabled and synchronous,
// so the driver reports a failing call through glDebugMessageCallback before the call returns,
// on the calling thread. The callback never throws (it runs inside the driver); it hands each
// message to the process-wide handler. The default handler records errors (type
// GL_DEBUG_TYPE_ERROR, and high-severity undefined behaviour) on the context that is current,
// prints medium/low-severity messages of other types to stderr ("gl: ..."), and drops
// notifications and shader-compiler diagnostics (program.h reports those from the info log,
// with file and line mapped back through the includes). check() then throws GlError with every
// recorded message, plus any glGetError() code the callback did not describe; every helper of
// runtime/gl calls it after its GL work, so a GL error surfaces as an exception at the helper that
// caused it. Tests call check() at the end of each test, so any GL error fails the test.
//
// Threading: GL state is per thread (the context current on it); so is the recorded error list.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "runtime/gl/gl.h"

namespace trillium::gl {

// A failed GL call, a failed context creation, or a shader that does not compile or link.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DebugMessage {
  GLenum source = 0;
  GLenum type = 0;
  GLuint id = 0;
  GLenum severity = 0;
  std::string text;

  // GL_DEBUG_TYPE_ERROR, or GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR of high severity.
  bool is_error() const;
  // "error [api, high] GL_INVALID_VALUE in glBufferStorage(...)"
  std::string describe() const;
};

using DebugHandler = std::function<void(const DebugMessage&)>;

// Replaces the process-wide handler (nullptr restores the default). The handler runs on the
// GL thread inside the driver's call: it must not throw and must not call GL.
void set_debug_handler(DebugHandler handler);

// The default handler's action for one message: record it on the current thread if it is an
// error (so check() throws), print it if it is a warning, drop it if it is a notification.
void default_debug_handler(const DebugMessage& message);

// Enables synchronous debug output on the current context and routes it to the handler.
void install_debug_output();

// Throws GlError("<where>: <messages>") if errors were recorded on this thread since the last
// check, or glGetError() reports one; clears both.
void check(std::string_view where);

// Errors recorded and not yet thrown, as text (empty if none); clears them. For tests that
// provoke an error on purpose.
std::string take_errors();

// "GL_INVALID_ENUM" etc.
std::string_view error_name(GLenum code);

}  // namespace trillium::gl
