// The camera convention of docs/design.md §1 (glTF world: right-handed, +Y up, metres).
//
// The ray through the continuous image point (x, y), in pixels from the top-left corner with y
// downwards, is
//   normalize(f + (2x/W - 1) tan(fov_x/2) r + (1 - 2y/H) tan(fov_y/2) u)
// with f = normalize(target - position), r = normalize(f x up), u = r x f and
// tan(fov_x/2) = (W/H) tan(fov_y/2). Pixel (row i, column j) has its centre at (j + 0.5, i + 0.5)
// and its value is the average over its square.
#pragma once

#include <cmath>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace trillium::conventions {

struct CameraFrame {
  glm::dvec3 position{0.0};
  glm::dvec3 forward{0.0, 0.0, -1.0};  // f
  glm::dvec3 right{1.0, 0.0, 0.0};     // r
  glm::dvec3 up{0.0, 1.0, 0.0};        // u
  double tan_half_fov_x = 1.0;
  double tan_half_fov_y = 1.0;
  int width = 1;
  int height = 1;
};

// fov_y_deg is the full vertical field of view in degrees.
inline CameraFrame make_camera(const glm::dvec3& position, const glm::dvec3& target,
                               const glm::dvec3& up, double fov_y_deg, int width, int height) {
  CameraFrame c;
  c.position = position;
  c.forward = glm::normalize(target - position);
  c.right = glm::normalize(glm::cross(c.forward, up));
  c.up = glm::cross(c.right, c.forward);
  c.tan_half_fov_y = std::tan(fov_y_deg * 3.14159265358979323846 / 360.0);
  c.tan_half_fov_x = c.tan_half_fov_y * double(width) / double(height);
  c.width = width;
  c.height = height;
  return c;
}

// Unit direction of the ray through continuous image point (x, y).
inline glm::dvec3 camera_ray(const CameraFrame& c, double x, double y) {
  const double sx = (2.0 * x / c.width - 1.0) * c.tan_half_fov_x;
  const double sy = (1.0 - 2.0 * y / c.height) * c.tan_half_fov_y;
  return glm::normalize(c.forward + sx * c.right + sy * c.up);
}

}  // namespace trillium::conventions
