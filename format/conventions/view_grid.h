// The view directions at which BRDF lobes are sliced ("octahedral-hemisphere", see
// format/container/archive.h ViewGrid), in the local frame (+Z the normal).
//
// The upper hemisphere maps onto the unit square by the hemi-octahedral map: (u, v) in [0, 1]^2,
// p = 2 (u, v) - 1, then the square is turned 45 degrees onto the diamond |x| + |y| <= 1,
//   x = (p.x + p.y) / 2,  y = (p.y - p.x) / 2,  z = 1 - |x| - |y|,  w_o = normalize(x, y, z),
// so the square's centre is the normal, its edges the horizon. An n x n grid puts slice (i, j)
// (row j, column i; index j * n + i) at (u, v) = (i, j) / (n - 1); a view is shaded by the
// bilinear blend of the four slices around its (u, v) (projection is linear, so blending slices
// is blending BRDFs). Views below the horizon (possible with shading normals) are first lifted to
// it; slices at the horizon itself are projected at a grazing angle of 89.9 degrees (the
// lifted view), where every BRDF of pipeline/brdf is finite.
//
// Energy correction (since format 1.2). A bilinear blend of slices has the blend of the slices'
// energies, which is not the lobe's energy at the view in between: a rough GGX metal's directional
// albedo climbs from 0.38 at 45 degrees to 0.99 at the horizon, and at n = 4 the blend of a
// 26.6-degree slice with three horizon slices is 46% too bright at 45 degrees. A view-dependent
// lobe may carry its directional albedo E(theta) = integral of P(w; w_o) cos(theta) dw sampled at
// theta_k = 90 k / (m - 1) degrees (k = 0..m-1, the last one evaluated at 89.9 degrees like the
// horizon slices); the shading then scales the blend by
//   E(theta_view) / sum_j beta_j E_j,   E_j = the energy of slice j (its root coefficients),
// so the blended lobe has the right energy at every view: exact in a white furnace at any n,
// and the same interpolation at the nodes (where the factor is 1 to the projection's accuracy).
// E(theta_view) is linear in theta between samples; views below the horizon count as 90 degrees.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::conventions {

inline constexpr double kMaxViewAngleDeg = 89.9;

// Unit view direction of (u, v) in [0, 1]^2.
inline glm::dvec3 hemi_oct_direction(double u, double v) {
  const double px = 2 * u - 1, py = 2 * v - 1;
  const double x = (px + py) / 2, y = (py - px) / 2;
  return glm::normalize(glm::dvec3(x, y, 1 - std::fabs(x) - std::fabs(y)));
}

// (u, v) of a view direction; directions below the horizon are lifted onto it first.
inline glm::dvec2 hemi_oct_coords(glm::dvec3 w) {
  w.z = std::max(w.z, 0.0);
  const double s = std::fabs(w.x) + std::fabs(w.y) + w.z;
  if (s == 0) return {0.5, 0.5};
  const double x = w.x / s, y = w.y / s;
  // Inverse of the 45-degree turn: p.x = x - y, p.y = x + y.
  return {std::clamp((x - y + 1) / 2, 0.0, 1.0), std::clamp((x + y + 1) / 2, 0.0, 1.0)};
}

// The view a slice is projected at: the grid node's direction, tilted up to at most 89.9 degrees
// from the normal.
inline glm::dvec3 slice_view(uint32_t i, uint32_t j, uint32_t n) {
  if (n < 2) return {0.0, 0.0, 1.0};
  glm::dvec3 w = hemi_oct_direction(double(i) / (n - 1), double(j) / (n - 1));
  const double min_z = std::cos(kMaxViewAngleDeg * 3.14159265358979323846 / 180.0);
  if (w.z < min_z) {
    const double r = std::sqrt(w.x * w.x + w.y * w.y);
    const double s = std::sqrt(1 - min_z * min_z) / r;
    w = {w.x * s, w.y * s, min_z};
  }
  return w;
}

// The four slices around a view and their bilinear weights (indices j * n + i).
struct SliceWeights {
  std::array<uint32_t, 4> slice{};
  std::array<double, 4> weight{};
};

inline SliceWeights slice_weights(const glm::dvec3& view, uint32_t n) {
  SliceWeights s;
  if (n < 2) {
    s.weight = {1, 0, 0, 0};
    return s;
  }
  const glm::dvec2 uv = hemi_oct_coords(view);
  const double x = uv.x * (n - 1), y = uv.y * (n - 1);
  const uint32_t i0 = std::min<uint32_t>(static_cast<uint32_t>(x), n - 2);
  const uint32_t j0 = std::min<uint32_t>(static_cast<uint32_t>(y), n - 2);
  const double fx = std::clamp(x - i0, 0.0, 1.0), fy = std::clamp(y - j0, 0.0, 1.0);
  s.slice = {j0 * n + i0, j0 * n + i0 + 1, (j0 + 1) * n + i0, (j0 + 1) * n + i0 + 1};
  s.weight = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  return s;
}

// The view angle (degrees from the normal) of albedo sample k of m: 90 k / (m - 1), the horizon
// sample tilted to 89.9 degrees.
inline double albedo_sample_angle_deg(uint32_t k, uint32_t m) {
  if (m < 2) return 0.0;
  return std::min(90.0 * double(k) / double(m - 1), kMaxViewAngleDeg);
}

// E(theta) of a view from m albedo samples, linear in theta between them.
inline double albedo_at(const float* albedo, uint32_t m, const glm::dvec3& view) {
  if (m == 0) return 0.0;
  if (m == 1) return albedo[0];
  const double z = std::clamp(view.z / glm::length(view), 0.0, 1.0);
  const double t = std::acos(z) / (3.14159265358979323846 / 2) * double(m - 1);
  const uint32_t k = std::min<uint32_t>(static_cast<uint32_t>(t), m - 2);
  const double f = std::clamp(t - double(k), 0.0, 1.0);
  return (1 - f) * albedo[k] + f * albedo[k + 1];
}

// The factor that gives a slice blend the lobe's energy at the view: E(view) / sum_j w_j E_j
// (slice_energy[j] by slice index); 1 when the blend has no energy to scale.
inline double energy_correction(const float* albedo, uint32_t m, const float* slice_energy,
                                const SliceWeights& s, const glm::dvec3& view) {
  double blended = 0;
  for (int q = 0; q < 4; ++q) blended += s.weight[q] * slice_energy[s.slice[q]];
  return blended > 0 ? albedo_at(albedo, m, view) / blended : 1.0;
}

}  // namespace trillium::conventions
