// The context layer: an OpenGL 4.5 core context, headless (EGL) or in a window (GLFW), behind
// one interface. Everything else in runtime/ only needs "a context is current on this thread".
//
// Headless (create_headless_context): EGL without any surface (EGL_KHR_surfaceless_context);
// rendering goes to framebuffer objects. The display is chosen in this order:
//   1. a hardware EGL device (EGL_EXT_device_enumeration + EGL_EXT_platform_device, a device
//      without EGL_MESA_device_software): NVIDIA's driver on a GPU machine;
//   2. Mesa's surfaceless platform (EGL_MESA_platform_surfaceless): llvmpipe on a machine
//      without a GPU;
//   3. any EGL device, software ones included.
// Hardware devices come first because with glvnd both vendors can be installed at once, and
// Mesa's surfaceless platform would then pick llvmpipe on a GPU machine. TRILLIUM_EGL_PLATFORM
// = "surfaceless" or "device" restricts the choice to one platform; TRILLIUM_EGL_DEVICE = n picks
// the n-th enumerated device.
//
// Window (create_window_context): GLFW, only where a display exists (display_available());
// tests run under `xvfb-run -a`.
//
// Both kinds are created with the debug flag and install error.h's debug output, and refuse
// (GlError naming what is missing) a context below OpenGL 4.5 or without compute shaders.
// A context is current on the creating thread after creation; make_current() moves it.
#pragma once

#include <memory>
#include <string>

#include "runtime/gl/gl.h"

struct GLFWwindow;

namespace trillium::gl {

struct ContextInfo {
  std::string vendor, renderer, version, glsl_version;
  std::string platform;  // "egl-device", "egl-surfaceless" or "glfw"
  std::string device;    // EGL device description (DRM node or driver name), if any
  int major = 0, minor = 0;
  bool software = false;  // llvmpipe, softpipe, swrast
  int max_compute_invocations = 0;
  int max_compute_group_size[3] = {0, 0, 0};
  int max_compute_group_count[3] = {0, 0, 0};
  int max_ssbo_bindings = 0;
  int max_compute_ssbo_blocks = 0;
  int max_fragment_ssbo_blocks = 0;
  long long max_ssbo_size = 0;
  int max_texture_size = 0;
  int ssbo_offset_alignment = 0;
  int ubo_offset_alignment = 0;
  int timer_query_bits = 0;

  // "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6, egl-surfaceless"
  std::string summary() const;
};

struct ContextOptions {
  int major = 4;
  int minor = 5;
  bool debug = true;  // debug context + error.h's debug output
};

class Context {
 public:
  virtual ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // Makes this context current on the calling thread.
  virtual void make_current() = 0;
  // Releases it from the calling thread.
  virtual void release_current() = 0;
  const ContextInfo& info() const { return info_; }

 protected:
  Context() = default;
  // Called by the implementations once the context is current: checks the version and
  // compute support, installs debug output, fills info_.
  void initialise(const ContextOptions& options, std::string platform, std::string device);

  ContextInfo info_;
};

// Throws GlError with every attempt's failure when no 4.5 core context can be made.
std::unique_ptr<Context> create_headless_context(const ContextOptions& options = {});

struct WindowOptions {
  int width = 1280, height = 720;
  std::string title = "Trillium";
  bool visible = true;
  bool vsync = false;
  ContextOptions context;
};

class WindowContext : public Context {
 public:
  ~WindowContext() override;
  void make_current() override;
  void release_current() override;
  GLFWwindow* window() const { return window_; }
  void swap_buffers();
  bool should_close() const;
  // Framebuffer size in pixels (differs from the window size on high-DPI displays).
  void framebuffer_size(int* width, int* height) const;

 private:
  friend std::unique_ptr<WindowContext> create_window_context(const WindowOptions&);
  WindowContext() = default;
  GLFWwindow* window_ = nullptr;
};

// True when an X11 or Wayland display is named by the environment.
bool display_available();

// Throws GlError when no display is available or GLFW cannot make a 4.5 core context.
std::unique_ptr<WindowContext> create_window_context(const WindowOptions& options = {});

}  // namespace trillium::gl
