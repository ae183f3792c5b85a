// trillium::embed::Camera: the caller's matrices read as the camera frame of
// format/conventions/camera.h plus the projection's depth terms (runtime/embed/trillium_view.h).
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>
#include <glm/geometric.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "runtime/embed/trillium_view.h"

namespace trillium::embed {
namespace {

// How far from exact a rigid view or a symmetric perspective may be (float matrices built
// from doubles, or composed in float, land within ~1e-6).
constexpr double kTolerance = 1e-4;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(fmt::format("trillium::embed::Camera: {}", what));
}

glm::dvec3 view_row(const glm::dmat4& v, int i) {
  return glm::dvec3(v[0][i], v[1][i], v[2][i]);
}

void check_rigid(const glm::dmat4& v) {
  require(v[0][3] == 0.0 && v[1][3] == 0.0 && v[2][3] == 0.0 && v[3][3] == 1.0,
          "the view matrix's last row is not (0, 0, 0, 1)");
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double expected = i == j ? 1.0 : 0.0;
      require(std::fabs(glm::dot(view_row(v, i), view_row(v, j)) - expected) < kTolerance,
              "the view matrix's rotation is not orthonormal (no scale or shear)");
    }
  }
  require(glm::dot(glm::cross(view_row(v, 0), view_row(v, 1)), view_row(v, 2)) > 0.0,
          "the view matrix mirrors (its rotation has determinant -1)");
}

// The terms a symmetric perspective with w_clip = -z_eye leaves zero.
void check_perspective(const glm::dmat4& p) {
  const double zeros[] = {p[0][1], p[0][2], p[0][3], p[1][0], p[1][2], p[1][3],
                          p[2][0], p[2][1], p[3][0], p[3][1], p[3][3]};
  for (double z : zeros) {
    require(std::fabs(z) < kTolerance,
            "the projection is not a symmetric perspective (off-centre, orthographic or "
            "skewed projections are not supported)");
  }
  require(std::fabs(p[2][3] + 1.0) < kTolerance, "the projection's w_clip is not -z_eye");
  require(p[0][0] > 0.0 && p[1][1] > 0.0 && std::isfinite(p[0][0]) && std::isfinite(p[1][1]),
          "the projection's field of view is not in (0, 180) degrees");
}

}  // namespace

Camera::Camera(const glm::mat4& view, const glm::mat4& projection) {
  const glm::dmat4 v(view), p(projection);
  check_rigid(v);
  check_perspective(p);
  // Eye position -R^T t; the view's rows are the eye's right, up and backward axes.
  const glm::dvec3 t(v[3]);
  frame_.position = -(t.x * view_row(v, 0) + t.y * view_row(v, 1) + t.z * view_row(v, 2));
  frame_.right = glm::normalize(view_row(v, 0));
  frame_.up = glm::normalize(view_row(v, 1));
  frame_.forward = -glm::normalize(view_row(v, 2));
  frame_.tan_half_fov_x = 1.0 / p[0][0];
  frame_.tan_half_fov_y = 1.0 / p[1][1];
  depth_terms_ = glm::dvec4(p[2][2], p[3][2], p[2][3], p[3][3]);
}

Camera::Camera(const float view[16], const float projection[16])
    : Camera(glm::make_mat4(view), glm::make_mat4(projection)) {}

Camera Camera::look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                       double fov_y_deg, double near, double far) {
  require(glm::length(target - eye) > 0.0, "look_at: the eye is the target");
  require(fov_y_deg > 0.0 && fov_y_deg < 180.0, "look_at: fov_y_deg outside (0, 180)");
  require(near > 0.0 && far > near, "look_at: expected 0 < near < far");
  Camera c;
  c.look_at_ = LookAt{eye, target, up, fov_y_deg};
  // glm::perspective's depth rows (right-handed, NDC z in [-1, 1]); their limit at far = inf.
  const bool infinite = std::isinf(far);
  c.depth_terms_ = glm::dvec4(infinite ? -1.0 : -(far + near) / (far - near),
                              infinite ? -2.0 * near : -2.0 * far * near / (far - near), -1.0, 0.0);
  return c;
}

conventions::CameraFrame Camera::frame(int width, int height) const {
  if (look_at_) {
    return conventions::make_camera(look_at_->eye, look_at_->target, look_at_->up,
                                    look_at_->fov_y_deg, width, height);
  }
  conventions::CameraFrame f = frame_;
  f.width = width;
  f.height = height;
  return f;
}

}  // namespace trillium::embed
