// Headless contexts through EGL (see context.h for the order in which displays are tried).
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/gl/context.h"
#include "runtime/gl/error.h"

namespace trillium::gl {
namespace {

bool has_extension(const char* list, std::string_view name) {
  if (!list) return false;
  std::string_view all(list);
  size_t pos = 0;
  while (pos < all.size()) {
    size_t end = all.find(' ', pos);
    if (end == std::string_view::npos) end = all.size();
    if (all.substr(pos, end - pos) == name) return true;
    pos = end + 1;
  }
  return false;
}

std::string egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default:
      return "EGL error " + std::to_string(e);
  }
}

class EglContext final : public Context {
 public:
  EglContext(EGLDisplay display, EGLContext context) : display_(display), context_(context) {}
  ~EglContext() override {
    if (eglGetCurrentContext() == context_) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    eglDestroyContext(display_, context_);
    // The display is shared by every context made on it (EGL displays are per process and
    // reference-counted by nothing), so it stays initialised: terminating it here would
    // destroy the other contexts of the process.
  }
  void make_current() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw GlError("eglMakeCurrent: " + egl_error_name(eglGetError()));
    }
  }
  void release_current() override {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
  void start(const ContextOptions& options, std::string platform, std::string device) {
    make_current();
    initialise(options, std::move(platform), std::move(device));
  }

 private:
  EGLDisplay display_;
  EGLContext context_;
};

struct Candidate {
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
  std::string device;
};

// Creates a 4.5 core context on an initialised display, or returns EGL_NO_CONTEXT with the
// reason in *why.
EGLContext make_context(EGLDisplay display, const ContextOptions& options, std::string* why) {
  const char* ext = eglQueryString(display, EGL_EXTENSIONS);
  if (!has_extension(ext, "EGL_KHR_surfaceless_context")) {
    *why = "no EGL_KHR_surfaceless_context";
    return EGL_NO_CONTEXT;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    *why = "eglBindAPI(EGL_OPENGL_API): " + egl_error_name(eglGetError());
    return EGL_NO_CONTEXT;
  }
  EGLConfig config = nullptr;
  if (!has_extension(ext, "EGL_KHR_no_config_context")) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(display, attribs, &config, 1, &count) || count < 1) {
      *why = "no EGL config with EGL_OPENGL_BIT";
      return EGL_NO_CONTEXT;
    }
  }
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            options.major,
                            EGL_CONTEXT_MINOR_VERSION,
                            options.minor,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_CONTEXT_OPENGL_DEBUG,
                            options.debug ? EGL_TRUE : EGL_FALSE,
                            EGL_NONE};
  EGLContext ctx = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
  if (ctx == EGL_NO_CONTEXT) {
    *why = "eglCreateContext(" + std::to_string(options.major) + "." +
           std::to_string(options.minor) + " core): " + egl_error_name(eglGetError());
  }
  return ctx;
}

std::string device_description(EGLDeviceEXT dev, PFNEGLQUERYDEVICESTRINGEXTPROC query) {
  if (!query) return "";
  const char* dev_ext = query(dev, EGL_EXTENSIONS);
  if (has_extension(dev_ext, "EGL_EXT_device_drm_render_node")) {
    if (const char* node = query(dev, EGL_DRM_RENDER_NODE_FILE_EXT)) return node;
  }
  if (has_extension(dev_ext, "EGL_EXT_device_drm")) {
    if (const char* node = query(dev, EGL_DRM_DEVICE_FILE_EXT)) return node;
  }
  return has_extension(dev_ext, "EGL_MESA_device_software") ? "software device" : "device";
}

}  // namespace

std::unique_ptr<Context> create_headless_context(const ContextOptions& options) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string only =
      std::getenv("TRILLIUM_EGL_PLATFORM") ? std::getenv("TRILLIUM_EGL_PLATFORM") : "";
  const int pick =
      std::getenv("TRILLIUM_EGL_DEVICE") ? std::atoi(std::getenv("TRILLIUM_EGL_DEVICE")) : -1;
  if (!only.empty() && only != "device" && only != "surfaceless") {
    throw GlError("TRILLIUM_EGL_PLATFORM is '" + only + "'; expected 'device' or 'surfaceless'");
  }
  std::string failures;
  auto fail = [&](const std::string& what) { failures += "\n  " + what; };

  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));

  // Devices, hardware first.
  std::vector<Candidate> hardware, software;
  const bool can_enumerate = has_extension(client, "EGL_EXT_device_enumeration") &&
                             has_extension(client, "EGL_EXT_platform_device") &&
                             get_platform_display && query_devices;
  if (only != "surfaceless") {
    if (!can_enumerate) {
      fail("device platform: no EGL_EXT_device_enumeration / EGL_EXT_platform_device");
    } else {
      EGLint count = 0;
      std::vector<EGLDeviceEXT> devices(16);
      if (!query_devices(static_cast<EGLint>(devices.size()), devices.data(), &count)) count = 0;
      if (count == 0) fail("device platform: eglQueryDevicesEXT found no device");
      for (EGLint d = 0; d < count; ++d) {
        if (pick >= 0 && d != pick) continue;
        const char* dev_ext =
            query_device_string ? query_device_string(devices[d], EGL_EXTENSIONS) : nullptr;
        Candidate c;
        c.display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[d], nullptr);
        c.platform = "egl-device";
        c.device =
            "#" + std::to_string(d) + " " + device_description(devices[d], query_device_string);
        if (c.display == EGL_NO_DISPLAY) {
          fail("device " + c.device +
               ": eglGetPlatformDisplayEXT: " + egl_error_name(eglGetError()));
          continue;
        }
        (has_extension(dev_ext, "EGL_MESA_device_software") ? software : hardware).push_back(c);
      }
    }
  }
  std::vector<Candidate> order = hardware;
  if (only != "device") {
    if (has_extension(client, "EGL_MESA_platform_surfaceless") && get_platform_display) {
      Candidate c;
      c.display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      c.platform = "egl-surfaceless";
      if (c.display != EGL_NO_DISPLAY) {
        order.push_back(c);
      } else {
        fail("surfaceless platform: eglGetPlatformDisplayEXT: " + egl_error_name(eglGetError()));
      }
    } else {
      fail("surfaceless platform: no EGL_MESA_platform_surfaceless");
    }
  }
  order.insert(order.end(), software.begin(), software.end());

  for (const Candidate& c : order) {
    const std::string name = c.platform + (c.device.empty() ? "" : " " + c.device);
    EGLint major = 0, minor = 0;
    if (!eglInitialize(c.display, &major, &minor)) {
      fail(name + ": eglInitialize: " + egl_error_name(eglGetError()));
      continue;
    }
    std::string why;
    EGLContext ctx = make_context(c.display, options, &why);
    if (ctx == EGL_NO_CONTEXT) {
      fail(name + ": " + why);
      continue;
    }
    auto context = std::make_unique<EglContext>(c.display, ctx);
    try {
      context->start(options, c.platform, c.device);
    } catch (const GlError& e) {
      fail(name + ": " + e.what());
      continue;
    }
    return context;
  }
  throw GlError("no headless OpenGL " + std::to_string(options.major) + "." +
                std::to_string(options.minor) + " core context could be created:" + failures);
}

}  // namespace trillium::gl
