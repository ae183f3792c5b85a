// The embedding API (runtime/embed/trillium_view.h) on llvmpipe, on the analytic scene: a camera
// from glm matrices gives the renderer's own image (look-at camera, runtime::ImageSpec); the
// object composites with the caller's depth (a quad in front of it occludes it, one behind it
// is occluded) in the standard and the reversed-Z conventions; the environment fills only what
// the caller left at its far depth; the caller's GL state is put back; cameras the API cannot
// use are refused.
#include <cmath>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/embed/trillium_view.h"
#include "runtime/gl/readback.h"
#include "runtime/render/renderer.h"
#include "tests/runtime/gl/gl_test_context.h"
#include "tests/runtime/scene/analytic_scene.h"

namespace trillium::embed {
namespace {

constexpr int kWidth = 64, kHeight = 48;
const glm::dvec3 kEye(1.5, 1.15, 2.1), kTarget(0.0, 0.35, 0.0);
constexpr double kFov = 50.0;

glm::mat4 view_matrix() {
  return glm::mat4(glm::lookAt(kEye, kTarget, glm::dvec3(0, 1, 0)));
}

glm::mat4 standard_projection() {
  return glm::mat4(glm::perspective(glm::radians(kFov), double(kWidth) / kHeight, 0.05, 100.0));
}

// Reversed, infinite-far depth with NDC z in [0, 1]: z_ndc = near / -z_eye.
glm::mat4 reversed_projection() {
  const float f = 1.0f / std::tan(float(glm::radians(kFov)) / 2.0f);
  glm::mat4 p(0.0f);
  p[0][0] = f * kHeight / kWidth;
  p[1][1] = f;
  p[2][3] = -1.0f;
  p[3][2] = 0.05f;
  return p;
}

double relative_mse(const image::Image& a, const image::Image& b) {
  double num = 0.0, den = 0.0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    num += (a.data[i] - b.data[i]) * (a.data[i] - b.data[i]);
    den += b.data[i] * b.data[i];
  }
  return num / den;
}

// The caller's own geometry: a flat-coloured quad at eye depth `depth` spanning NDC x in
// [x0, x1], drawn with the caller's projection (so it lands in the caller's depth convention).
class QuadPainter {
 public:
  QuadPainter() {
    const char* vs =
        "#version 450 core\n"
        "uniform mat4 u_projection; uniform vec2 u_x; uniform float u_depth;\n"
        "void main() {\n"
        "  vec2 c = vec2((gl_VertexID & 1) != 0 ? u_x.y : u_x.x, (gl_VertexID & 2) != 0 ? 1.0 : "
        "-1.0);\n"
        "  vec4 e = vec4(c * u_depth / vec2(u_projection[0][0], u_projection[1][1]), -u_depth, "
        "1);\n"
        "  gl_Position = u_projection * e;\n"
        "}\n";
    const char* fs =
        "#version 450 core\nuniform vec4 u_color; out vec4 o; void main() { o = u_color; }\n";
    program_ = glCreateProgram();
    for (auto [type, src] : {std::pair{GL_VERTEX_SHADER, vs}, std::pair{GL_FRAGMENT_SHADER, fs}}) {
      const GLuint s = glCreateShader(type);
      glShaderSource(s, 1, &src, nullptr);
      glCompileShader(s);
      glAttachShader(program_, s);
      glDeleteShader(s);
    }
    glLinkProgram(program_);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    EXPECT_EQ(ok, GL_TRUE);
    glCreateVertexArrays(1, &vao_);
  }
  ~QuadPainter() {
    glDeleteProgram(program_);
    glDeleteVertexArrays(1, &vao_);
  }
  void draw(const glm::mat4& projection, float x0, float x1, float depth, glm::vec4 color) const {
    glUseProgram(program_);
    glUniformMatrix4fv(glGetUniformLocation(program_, "u_projection"), 1, GL_FALSE,
                       glm::value_ptr(projection));
    glUniform2f(glGetUniformLocation(program_, "u_x"), x0, x1);
    glUniform1f(glGetUniformLocation(program_, "u_depth"), depth);
    glUniform4fv(glGetUniformLocation(program_, "u_color"), 1, glm::value_ptr(color));
    glBindVertexArray(vao_);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }

 private:
  GLuint program_ = 0, vao_ = 0;
};

class EmbedView : public gl::testing::GlTest {
 public:
  static View& view() {
    static View* v = new View(testing::analytic_resident_scene({}, 1));
    return *v;
  }
  static FrameSettings settings(runtime::Background background) {
    FrameSettings s = view().default_settings();
    s.shading.background = background;
    return s;
  }
  void SetUp() override {
    GlTest::SetUp();
    fb_ = std::make_unique<gl::Framebuffer>(kWidth, kHeight, GL_RGBA32F, true);
  }
  void TearDown() override {
    fb_.reset();
    GlTest::TearDown();
  }
  Target target() const { return Target{fb_->id(), 0, 0, kWidth, kHeight}; }
  void clear(float depth) const {
    const GLfloat zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(fb_->id(), GL_COLOR, 0, zero);
    glClearNamedFramebufferfv(fb_->id(), GL_DEPTH, 0, &depth);
  }
  std::unique_ptr<gl::Framebuffer> fb_;
};

TEST_F(EmbedView, MatrixCameraGivesTheLookAtImage) {
  View& v = view();
  v.finish_uploads();
  const FrameSettings s = settings(runtime::Background::kEnvironment);
  runtime::ImageSpec spec;
  spec.width = kWidth;
  spec.height = kHeight;
  spec.camera.position = kEye;
  spec.camera.target = kTarget;
  spec.camera.fov_y_deg = kFov;
  v.renderer().render(s.shading, spec);
  const image::Image reference = v.renderer().read_linear();

  clear(1.0f);
  v.draw(Camera(view_matrix(), standard_projection()), target(), s);
  const image::Image embedded = gl::read_framebuffer(*fb_, 4);
  // The composite copies the frame exactly; the camera from float matrices moves it by rounding.
  EXPECT_EQ(embedded.data, v.renderer().read_linear().data);
  const double mse = relative_mse(embedded, reference);
  std::printf("matrix camera vs look-at camera: relative MSE %.3g\n", mse);
  EXPECT_LT(mse, 1e-6);
}

// Draws a red quad in front of everything over the left third of the image and a green one
// behind everything over the right third, around the object, then checks every pixel.
void expect_composite(const image::Image& out, const image::Image& object) {
  int occluded = 0, in_front = 0, behind = 0;
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      const float a = object.at(x, y, 3);
      const glm::vec4 got(out.at(x, y, 0), out.at(x, y, 1), out.at(x, y, 2), out.at(x, y, 3));
      const glm::vec4 obj(object.at(x, y, 0), object.at(x, y, 1), object.at(x, y, 2), a);
      const float ndc_x = (x + 0.5f) / out.width * 2.0f - 1.0f;
      if (ndc_x < -0.4f) {
        ASSERT_EQ(got, glm::vec4(1, 0, 0, 1)) << "front quad at " << x << ", " << y;
        occluded += a > 0.0f;
      } else if (ndc_x > 0.4f) {
        ASSERT_EQ(got, a > 0.0f ? obj : glm::vec4(0, 1, 0, 1)) << "back quad at " << x << ", " << y;
        (a > 0.0f ? in_front : behind) += 1;
      } else {
        ASSERT_EQ(got, obj) << "object alone at " << x << ", " << y;
      }
    }
  }
  EXPECT_GT(occluded, 50);
  EXPECT_GT(in_front, 50);
  EXPECT_GT(behind, 20);
}

void composite_test(Target target, const gl::Framebuffer& fb, bool reversed, bool quads_first) {
  const glm::mat4 projection = reversed ? reversed_projection() : standard_projection();
  const Camera camera(view_matrix(), projection);
  const FrameSettings s = EmbedView::settings(runtime::Background::kBlack);
  QuadPainter painter;
  glBindFramebuffer(GL_FRAMEBUFFER, fb.id());
  glViewport(0, 0, kWidth, kHeight);
  glClipControl(GL_LOWER_LEFT, reversed ? GL_ZERO_TO_ONE : GL_NEGATIVE_ONE_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(reversed ? GL_GREATER : GL_LESS);
  auto quads = [&] {
    painter.draw(projection, -1.0f, -0.4f, 0.5f, glm::vec4(1, 0, 0, 1));
    painter.draw(projection, 0.4f, 1.0f, 50.0f, glm::vec4(0, 1, 0, 1));
  };
  if (quads_first) quads();
  EmbedView::view().draw(camera, target, s);
  if (!quads_first) quads();
  const image::Image out = gl::read_framebuffer(fb, 4);
  const image::Image object = EmbedView::view().renderer().read_linear();
  glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glDepthFunc(GL_LESS);
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  expect_composite(out, object);
}

TEST_F(EmbedView, CompositesWithTheCallersDepth) {
  for (bool first : {true, false}) {
    SCOPED_TRACE(first ? "quads drawn first" : "quads drawn after");
    clear(1.0f);
    composite_test(target(), *fb_, false, first);
  }
}

TEST_F(EmbedView, CompositesWithReversedInfiniteDepth) {
  for (bool first : {true, false}) {
    SCOPED_TRACE(first ? "quads drawn first" : "quads drawn after");
    clear(0.0f);
    composite_test(target(), *fb_, true, first);
  }
}

TEST_F(EmbedView, EnvironmentFillsOnlyWhatTheCallerLeftAtFarDepth) {
  const glm::mat4 projection = standard_projection();
  QuadPainter painter;
  clear(1.0f);
  glBindFramebuffer(GL_FRAMEBUFFER, fb_->id());
  glViewport(0, 0, kWidth, kHeight);
  glEnable(GL_DEPTH_TEST);
  painter.draw(projection, 0.4f, 1.0f, 50.0f, glm::vec4(0, 1, 0, 1));
  view().draw(Camera(view_matrix(), projection), target(),
              settings(runtime::Background::kEnvironment));
  const image::Image out = gl::read_framebuffer(*fb_, 4);
  const image::Image frame = view().renderer().read_linear();
  glDisable(GL_DEPTH_TEST);
  int sky = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const bool quad = (x + 0.5f) / kWidth * 2.0f - 1.0f > 0.4f;
      const bool object = frame.at(x, y, 3) > 0.0f;
      for (int c = 0; c < 4; ++c) {
        const float expected =
            quad && !object ? (c == 1 || c == 3 ? 1.0f : 0.0f) : frame.at(x, y, c);
        ASSERT_EQ(out.at(x, y, c), expected) << x << ", " << y << " channel " << c;
      }
      sky += !quad && !object && frame.at(x, y, 2) > 0.0f;
    }
  }
  EXPECT_GT(sky, 20) << "the environment should show where nothing was drawn";
}

TEST_F(EmbedView, PutsTheCallersStateBack) {
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(3, 4, 20, 10);
  glDepthFunc(GL_GEQUAL);
  glDepthMask(GL_FALSE);
  glEnable(GL_CULL_FACE);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  clear(1.0f);
  view().draw(Camera(view_matrix(), standard_projection()), target(),
              settings(runtime::Background::kBlack));
  GLint fbo = -1, viewport[4] = {}, func = 0, depth_mode = 0;
  GLboolean mask = GL_TRUE;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
  glGetIntegerv(GL_VIEWPORT, viewport);
  glGetIntegerv(GL_DEPTH_FUNC, &func);
  glGetBooleanv(GL_DEPTH_WRITEMASK, &mask);
  glGetIntegerv(GL_CLIP_DEPTH_MODE, &depth_mode);
  EXPECT_EQ(fbo, 0);
  EXPECT_EQ(glm::ivec4(viewport[0], viewport[1], viewport[2], viewport[3]),
            glm::ivec4(3, 4, 20, 10));
  EXPECT_EQ(func, GL_GEQUAL);
  EXPECT_EQ(mask, GL_FALSE);
  EXPECT_EQ(depth_mode, GL_ZERO_TO_ONE);
  EXPECT_TRUE(glIsEnabled(GL_CULL_FACE));
  EXPECT_FALSE(glIsEnabled(GL_DEPTH_TEST));
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
}

TEST(EmbedCamera, RefusesWhatItCannotUse) {
  glm::mat4 off_centre = standard_projection();
  off_centre[2][0] = 0.1f;  // a shifted frustum
  EXPECT_THROW(Camera(view_matrix(), off_centre), std::invalid_argument);
  EXPECT_THROW(Camera(view_matrix(), glm::ortho(-1.0f, 1.0f, -1.0f, 1.0f, 0.1f, 10.0f)),
               std::invalid_argument);
  EXPECT_THROW(Camera(glm::scale(view_matrix(), glm::vec3(2.0f)), standard_projection()),
               std::invalid_argument);
  EXPECT_THROW(Camera::look_at(kEye, kEye, glm::dvec3(0, 1, 0), kFov, 0.1, 10.0),
               std::invalid_argument);
}

TEST(EmbedCamera, ReadsTheLookAtFrameFromMatrices) {
  const conventions::CameraFrame m =
      Camera(view_matrix(), standard_projection()).frame(kWidth, kHeight);
  const conventions::CameraFrame l =
      Camera::look_at(kEye, kTarget, glm::dvec3(0, 1, 0), kFov, 0.05, 100.0).frame(kWidth, kHeight);
  EXPECT_LT(glm::length(m.position - l.position), 1e-6);
  EXPECT_LT(glm::length(m.forward - l.forward), 1e-6);
  EXPECT_LT(glm::length(m.right - l.right), 1e-6);
  EXPECT_LT(glm::length(m.up - l.up), 1e-6);
  EXPECT_NEAR(m.tan_half_fov_x, l.tan_half_fov_x, 1e-6);
  EXPECT_NEAR(m.tan_half_fov_y, l.tan_half_fov_y, 1e-6);
  const glm::dvec4 d = Camera(view_matrix(), standard_projection()).depth_terms();
  const glm::dvec4 e =
      Camera::look_at(kEye, kTarget, glm::dvec3(0, 1, 0), kFov, 0.05, 100.0).depth_terms();
  EXPECT_LT(glm::length(d - e), 1e-5);
}

}  // namespace
}  // namespace trillium::embed
