#include "samples/player/orbit_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace trillium::player {
namespace {
constexpr double kMaxPitch = 89.0 * 3.14159265358979323846 / 180.0;
}

OrbitCamera::OrbitCamera(const runtime::CameraSpec& c)
    : target_(c.target), fov_(c.fov_y_deg), up_(c.up) {
  const glm::dvec3 d = c.position - c.target;
  distance_ = std::max(glm::length(d), 1e-6);
  pitch_ = std::asin(std::clamp(d.y / distance_, -1.0, 1.0));
  yaw_ = std::atan2(d.x, d.z);
}

runtime::CameraSpec OrbitCamera::spec() const {
  runtime::CameraSpec c;
  c.target = target_;
  c.position = target_ + distance_ * glm::dvec3(std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_),
                                                std::cos(pitch_) * std::cos(yaw_));
  c.up = glm::dvec3(0.0, 1.0, 0.0);
  c.fov_y_deg = fov_;
  return c;
}

void OrbitCamera::orbit(double d_yaw, double d_pitch) {
  yaw_ += d_yaw;
  pitch_ = std::clamp(pitch_ + d_pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::pan(double right, double up) {
  const runtime::CameraSpec c = spec();
  const glm::dvec3 f = glm::normalize(c.target - c.position);
  const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
  const glm::dvec3 u = glm::cross(r, f);
  target_ += distance_ * (right * r + up * u);
}

void OrbitCamera::zoom(double steps) {
  distance_ = std::max(distance_ * std::exp(-steps / 8.0), 1e-4);
}

embed::Camera embed_camera(const runtime::CameraSpec& c, float near) {
  return embed::Camera::look_at(c.position, c.target, c.up, c.fov_y_deg, near,
                                std::numeric_limits<double>::infinity());
}

}  // namespace trillium::player
