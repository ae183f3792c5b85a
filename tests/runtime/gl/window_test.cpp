// A GLFW window context (run under xvfb-run -a by ctest): the same 4.5 core features as the
// headless one, a default framebuffer that can be read back, and buffer swaps.
#include <gtest/gtest.h>

#include "runtime/gl/context.h"
#include "runtime/gl/error.h"
#include "runtime/gl/readback.h"

namespace trillium::gl {
namespace {

TEST(WindowContext, OpensA45CoreWindowAndReadsItsFramebuffer) {
  ASSERT_TRUE(display_available()) << "run under xvfb-run -a";
  WindowOptions options;
  options.width = 64;
  options.height = 48;
  options.visible = false;
  auto window = create_window_context(options);
  EXPECT_EQ(window->info().platform, "glfw");
  EXPECT_GE(window->info().major * 10 + window->info().minor, 45) << window->info().version;
  EXPECT_GT(window->info().max_compute_invocations, 0);
  int w = 0, h = 0;
  window->framebuffer_size(&w, &h);
  ASSERT_EQ(w, 64);
  ASSERT_EQ(h, 48);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, w, h);
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const image::Image img = read_framebuffer(0, w, h, 3);
  EXPECT_EQ(img.at(10, 10, 1), 1.0f);
  EXPECT_EQ(img.at(10, 10, 0), 0.0f);
  window->swap_buffers();
  EXPECT_FALSE(window->should_close());
  EXPECT_EQ(take_errors(), "");
}

TEST(WindowContext, RefusesWithoutADisplay) {
  const char* display = std::getenv("DISPLAY");
  const std::string saved = display ? display : "";
  unsetenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const std::string saved_wayland = wayland ? wayland : "";
  unsetenv("WAYLAND_DISPLAY");
  EXPECT_FALSE(display_available());
  EXPECT_THROW(create_window_context(), GlError);
  if (!saved.empty()) setenv("DISPLAY", saved.c_str(), 1);
  if (!saved_wayland.empty()) setenv("WAYLAND_DISPLAY", saved_wayland.c_str(), 1);
}

}  // namespace
}  // namespace trillium::gl
