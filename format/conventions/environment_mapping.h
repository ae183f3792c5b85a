// The environment convention of docs/design.md §1.
//
// An equirectangular map (2:1) maps world direction d = (x, y, z) to
//   u = 0.5 + atan2(z, x) / (2 pi),   v = acos(y) / pi,
// (u, v) = (0, 0) at the top-left of the image as stored: the centre faces +X, u = 0.75 faces +Z,
// the top row is +Y. Each texel is a constant-radiance patch (nearest lookup).
// A scene's environment rotation phi (degrees) rotates the lookup direction about +Y by the
// right-hand rule before the mapping: the radiance seen in direction d is the map's value at
// R_y(phi) d.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::conventions {

inline constexpr double kPi = 3.14159265358979323846;

inline glm::dvec2 equirect_uv(const glm::dvec3& d) {
  const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const double y = std::clamp(d.y / len, -1.0, 1.0);
  return {0.5 + std::atan2(d.z, d.x) / (2.0 * kPi), std::acos(y) / kPi};
}

// Unit direction at (u, v) (inverse of equirect_uv).
inline glm::dvec3 equirect_direction(double u, double v) {
  const double phi = (u - 0.5) * 2.0 * kPi;  // atan2(z, x)
  const double theta = v * kPi;              // acos(y)
  const double s = std::sin(theta);
  return {s * std::cos(phi), std::cos(theta), s * std::sin(phi)};
}

// R_y(phi) d, right-hand rule about +Y: x' = cos x + sin z, z' = -sin x + cos z.
inline glm::dvec3 rotate_y(const glm::dvec3& d, double phi_deg) {
  const double a = phi_deg * kPi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  return {c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

// Texel (column, row) of a W x H map holding direction d, nearest lookup (clamped to the image).
inline void equirect_texel(const glm::dvec3& d, int width, int height, int* col, int* row) {
  const glm::dvec2 uv = equirect_uv(d);
  *col = std::clamp(static_cast<int>(std::floor(uv.x * width)), 0, width - 1);
  *row = std::clamp(static_cast<int>(std::floor(uv.y * height)), 0, height - 1);
}

// Solid angle of texel row `row` of a W x H equirectangular map (every texel of a row has the
// same): (2 pi / W) (cos theta_top - cos theta_bottom).
inline double equirect_texel_solid_angle(int row, int width, int height) {
  const double t0 = kPi * row / height, t1 = kPi * (row + 1) / height;
  return (2.0 * kPi / width) * (std::cos(t0) - std::cos(t1));
}

}  // namespace trillium::conventions
