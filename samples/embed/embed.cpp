// trillium-embed: Trillium drawn into a program's own frame, through the installed package only.
// The program owns everything around the object: its EGL context (headless, surfaceless), its
// framebuffer (RGBA32F colour + 32-bit depth), its camera (glm matrices); Trillium draws into it
// (runtime/embed/trillium_view.h). The image is written as a linear EXR (A = coverage).
//
//   trillium-embed OBJECT.glb LIGHT.glb OUT.exr WIDTHxHEIGHT px,py,pz,tx,ty,tz,fov_y_deg
//
// The camera means what trillium-player --camera means (up +Y), so both render the same image.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <vector>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>

#include "format/image/image.h"
#include "runtime/embed/trillium_view.h"

namespace {

// A GL 4.5 core context on Mesa's surfaceless platform (llvmpipe without a GPU), made current.
void make_headless_context() {
  EGLDisplay display =
      eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr) ||
      !eglBindAPI(EGL_OPENGL_API))
    throw std::runtime_error("no surfaceless EGL display");
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                               4,
                               EGL_CONTEXT_MINOR_VERSION,
                               5,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK,
                               EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                               EGL_NONE};
  EGLContext context = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
  if (context == EGL_NO_CONTEXT ||
      !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
    throw std::runtime_error("no OpenGL 4.5 core context");
}

// The program's own framebuffer: linear float colour and a depth buffer.
GLuint make_framebuffer(int width, int height) {
  GLuint colour = 0, depth = 0, fbo = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &colour);
  glTextureStorage2D(colour, 1, GL_RGBA32F, width, height);
  glCreateRenderbuffers(1, &depth);
  glNamedRenderbufferStorage(depth, GL_DEPTH_COMPONENT32F, width, height);
  glCreateFramebuffers(1, &fbo);
  glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, colour, 0);
  glNamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("framebuffer incomplete");
  return fbo;
}

// GL's rows go bottom-up, an image file's top-down.
trillium::image::Image read_rgba(GLuint fbo, int width, int height) {
  std::vector<float> rows(size_t(width) * height * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
  trillium::image::Image img(width, height, 4);
  for (int y = 0; y < height; ++y)
    for (int i = 0; i < width * 4; ++i)
      img.data[size_t(y) * width * 4 + i] = rows[size_t(height - 1 - y) * width * 4 + i];
  return img;
}

}  // namespace

int main(int argc, char** argv) try {
  int width = 0, height = 0;
  float p[7] = {};
  if (argc != 6 || std::sscanf(argv[4], "%dx%d", &width, &height) != 2 ||
      std::sscanf(argv[5], "%f,%f,%f,%f,%f,%f,%f", &p[0], &p[1], &p[2], &p[3], &p[4], &p[5],
                  &p[6]) != 7) {
    std::fprintf(stderr, "usage: %s OBJECT.glb LIGHT.glb OUT.exr WxH px,py,pz,tx,ty,tz,fov\n",
                 argv[0]);
    return 2;
  }
  make_headless_context();
  const GLuint fbo = make_framebuffer(width, height);
  // [embed-snippet]
  trillium::embed::View view(argv[1], {argv[2]});  // your GL 4.5 context is current
  view.finish_uploads();                           // or let the finer bands stream in
  trillium::embed::FrameSettings settings = view.default_settings();
  const glm::mat4 camera_view =
      glm::lookAt(glm::vec3(p[0], p[1], p[2]), glm::vec3(p[3], p[4], p[5]), glm::vec3(0, 1, 0));
  const glm::mat4 projection =
      glm::perspective(glm::radians(p[6]), float(width) / float(height), 0.01f, 1000.0f);
  // Per frame, with your framebuffer bound, its depth cleared, and your scene drawn before or
  // after: the object depth-tests against it and writes its depth.
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, width, height);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  view.draw(trillium::embed::Camera(camera_view, projection), trillium::embed::Target::current(),
            settings);
  // [embed-snippet]
  trillium::image::write_exr(argv[3], read_rgba(fbo, width, height),
                             {{"software", "trillium-embed"}});
  std::printf("wrote %s (%d x %d, %s)\n", argv[3], width, height,
              trillium::runtime::describe(settings.shading).c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "trillium-embed: %s\n", e.what());
  return 1;
}
