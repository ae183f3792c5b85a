// Maps from the unit square [0, 1)^2 to directions, with their densities per steradian. Used by
// the BRDF samplers and by the reference renderer's lights. Local frame: +Z is the pole.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"

namespace trillium::brdf {

// Cosine-weighted hemisphere about +Z (Malley: a uniform disk point lifted to the hemisphere;
// the disk point comes from Shirley-Chiu's concentric map, which keeps strata compact).
inline glm::dvec3 square_to_cosine_hemisphere(const glm::dvec2& u) {
  const double a = 2.0 * u.x - 1.0, b = 2.0 * u.y - 1.0;
  double r = 0.0, phi = 0.0;
  if (a != 0.0 || b != 0.0) {
    if (std::abs(a) > std::abs(b)) {
      r = a;
      phi = (kPi / 4.0) * (b / a);
    } else {
      r = b;
      phi = (kPi / 2.0) - (kPi / 4.0) * (a / b);
    }
  }
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  return {x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y))};
}
inline double cosine_hemisphere_pdf(const glm::dvec3& w) {
  return w.z > 0.0 ? w.z * kInvPi : 0.0;
}

// Uniform over the whole sphere.
inline glm::dvec3 square_to_uniform_sphere(const glm::dvec2& u) {
  const double z = 1.0 - 2.0 * u.x;
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  const double phi = 2.0 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// Uniform over the cone of directions within angle theta_max of +Z (cos_max = cos theta_max).
// 1 - cos_max is passed separately so tiny cones (a 0.5 degree sun) keep their precision.
inline glm::dvec3 square_to_uniform_cone(const glm::dvec2& u, double one_minus_cos_max) {
  const double one_minus_z = u.x * one_minus_cos_max;
  const double z = 1.0 - one_minus_z;
  const double r = std::sqrt(std::max(0.0, one_minus_z * (2.0 - one_minus_z)));
  const double phi = 2.0 * kPi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}
inline double uniform_cone_pdf(double one_minus_cos_max) {
  return 1.0 / (2.0 * kPi * one_minus_cos_max);
}

}  // namespace trillium::brdf
