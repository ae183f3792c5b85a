// Window contexts through GLFW.
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "runtime/gl/context.h"
#include "runtime/gl/error.h"

namespace trillium::gl {
namespace {

// GLFW is process-global: initialised with the first window, terminated with the last.
std::mutex g_glfw_mutex;
int g_glfw_windows = 0;
thread_local std::string t_glfw_error;

void on_glfw_error(int code, const char* text) {
  t_glfw_error = "GLFW error " + std::to_string(code) + ": " + (text ? text : "");
}

}  // namespace

bool display_available() {
  for (const char* var : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* v = std::getenv(var);
    if (v && *v) return true;
  }
  return false;
}

std::unique_ptr<WindowContext> create_window_context(const WindowOptions& options) {
  if (!display_available()) {
    throw GlError(
        "window context: no display (DISPLAY and WAYLAND_DISPLAY unset); use a "
        "headless context or run under xvfb-run -a");
  }
  {
    std::lock_guard lock(g_glfw_mutex);
    glfwSetErrorCallback(on_glfw_error);
    if (g_glfw_windows == 0 && !glfwInit()) {
      throw GlError("glfwInit failed: " + t_glfw_error);
    }
    ++g_glfw_windows;
  }
  // From here on the destructor balances the count.
  std::unique_ptr<WindowContext> w(new WindowContext());
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, options.context.major);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, options.context.minor);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, options.context.debug ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
  w->window_ =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (!w->window_) {
    throw GlError("glfwCreateWindow (OpenGL " + std::to_string(options.context.major) + "." +
                  std::to_string(options.context.minor) + " core): " + t_glfw_error);
  }
  glfwMakeContextCurrent(w->window_);
  glfwSwapInterval(options.vsync ? 1 : 0);
  w->initialise(options.context, "glfw", "");
  return w;
}

WindowContext::~WindowContext() {
  if (window_) {
    if (glfwGetCurrentContext() == window_) glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
  }
  std::lock_guard lock(g_glfw_mutex);
  if (--g_glfw_windows == 0) glfwTerminate();
}

void WindowContext::make_current() {
  glfwMakeContextCurrent(window_);
}
void WindowContext::release_current() {
  glfwMakeContextCurrent(nullptr);
}
void WindowContext::swap_buffers() {
  glfwSwapBuffers(window_);
}
bool WindowContext::should_close() const {
  return glfwWindowShouldClose(window_) != 0;
}
void WindowContext::framebuffer_size(int* width, int* height) const {
  glfwGetFramebufferSize(window_, width, height);
}

}  // namespace trillium::gl
