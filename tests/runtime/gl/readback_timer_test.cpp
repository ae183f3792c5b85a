// Framebuffer readback orientation and values; GPU timer queries.
#include <gtest/gtest.h>

#include "runtime/gl/gpu_timer.h"
#include "runtime/gl/program.h"
#include "runtime/gl/readback.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl {
namespace {

using testing::GlTest;

TEST_F(GlTest, ReadbackPutsTheTopRowFirst) {
  Framebuffer fb(8, 6);
  fb.bind();
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.25f, 0.5f, 0.75f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // GL's y runs upwards: the scissor box [0, 2) in y is the bottom two rows of the picture.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 8, 2);
  glClearColor(3.0f, -1.0f, 1e6f, 1.0f);  // float target: nothing is clamped
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  check("clear");
  const image::Image img = read_framebuffer(fb, 3);
  ASSERT_EQ(img.width, 8);
  ASSERT_EQ(img.height, 6);
  ASSERT_EQ(img.channels, 3);
  EXPECT_EQ(img.at(0, 0, 0), 0.25f);  // top row: the first clear
  EXPECT_EQ(img.at(7, 3, 2), 0.75f);
  EXPECT_EQ(img.at(0, 4, 0), 3.0f);  // bottom two rows: the scissored clear
  EXPECT_EQ(img.at(7, 5, 1), -1.0f);
  EXPECT_EQ(img.at(3, 5, 2), 1e6f);
  const image::Image rgba = read_framebuffer(fb, 4);
  EXPECT_EQ(rgba.at(2, 2, 3), 1.0f);
  EXPECT_THROW(read_framebuffer(fb, 2), GlError);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

TEST_F(GlTest, GpuTimerMeasuresWithoutBlocking) {
  ShaderLibrary lib;
  lib.add("spin.comp.glsl",
          "#version 450 core\n"
          "layout(local_size_x = 64) in;\n"
          "layout(std430, binding = 0) buffer B { float v[]; };\n"
          "void main() { float x = float(gl_GlobalInvocationID.x);\n"
          "  for (int i = 0; i < 2000; ++i) x = sin(x) + 1.0;\n"
          "  v[gl_GlobalInvocationID.x] = x; }\n");
  Program p = Program::compute(lib, "spin.comp.glsl");
  Buffer b(64 * 64 * 4, 0);
  b.bind_storage(0);
  GpuTimer timer(3);
  EXPECT_FALSE(timer.poll().has_value());
  for (int k = 0; k < 2; ++k) {
    timer.begin();
    p.dispatch(64);
    timer.end();
  }
  EXPECT_EQ(timer.outstanding(), 2);
  EXPECT_THROW(timer.end(), GlError);
  const auto first = timer.wait();
  ASSERT_TRUE(first.has_value());
  EXPECT_GE(*first, 0.0);
  glFinish();
  const auto second = timer.poll();  // finished: available without waiting
  ASSERT_TRUE(second.has_value());
  EXPECT_GE(*second, 0.0);
  EXPECT_EQ(timer.outstanding(), 0);
  // Four brackets on a ring of three: the oldest is dropped, not waited for.
  for (int k = 0; k < 4; ++k) {
    timer.begin();
    p.dispatch(1);
    timer.end();
  }
  EXPECT_EQ(timer.dropped(), 1u);
  EXPECT_EQ(timer.outstanding(), 3);
  while (timer.wait()) {
  }
}

}  // namespace
}  // namespace trillium::gl
