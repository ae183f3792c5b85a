// The equal-area octahedral map of the sphere onto the unit square (Clarberg 2008, "Fast
// equal-area mapping of the (hemi)sphere using SIMD"): the layout of the format's
// PrefilteredEnvironment (format/container/archive.h, mapping "equal-area-octahedral").
// Mirrored in shaders/octahedral_map.glsl; tests/runtime/lighting checks that they agree.
//
// Orientation (world axes, glTF: +Y up). With s = 2u - 1, t = 2v - 1 in [-1, 1]:
//   - the centre (u, v) = (0.5, 0.5) is +Y; the inner diamond |s| + |t| <= 1 is the upper
//     hemisphere y >= 0, its boundary the horizon y = 0; the four corners are -Y;
//   - +s points to +X, +t to +Z: (1, 0.5) -> +X, (0, 0.5) -> -X, (0.5, 1) -> +Z, (0.5, 0) -> -Z.
// Direction d = (x, y, z) -> square: r = sqrt(1 - |y|) (evaluated as
//   sqrt((x^2 + z^2) / (1 + |y|)), the same for unit d but exact near the poles), phi = atan2(|z|,
//   |x|) in [0, pi/2], b = r phi / (pi/2), a = r - b; below the horizon (y < 0) fold (a, b) -> (1 -
//   b, 1 - a); s = copysign(a, x), t = copysign(b, z).
// Square -> direction: a = |s|, b = |t|, e = 1 - (a + b) (> 0 above the horizon), r = 1 - |e|,
//   phi = ((b - a) / r + 1) pi / 4 (any value when r = 0), y = copysign(1 - r^2, e),
//   x = copysign(cos(phi) r sqrt(2 - r^2), s), z = copysign(sin(phi) r sqrt(2 - r^2), t).
// The map is area-preserving: a region of the square of area A covers 4 pi A steradians, so
// every texel of an N x N map has solid angle 4 pi / N^2 and a texel of mip m is the exact mean
// of the four texels it covers at mip m - 1.
//
// Texels: an N x N level (N a power of two), texel (column i, row j) covers
// u in [i/N, (i+1)/N), v in [j/N, (j+1)/N); rows are stored in order of increasing v (row 0,
// v near 0, first: "top to bottom" in archive.h). Mip m has size max(N >> m, 1).
//
// Seams: the square's edges fold about their midpoints (the edge points (1, t) and (1, -t) are
// the same direction, likewise on every side), and the four corners are one point (-Y). So the
// texel across an edge of an n x n level is the mirror image along that edge:
//   column -1 -> column 0 with row n-1-j;   column n -> column n-1 with row n-1-j
//   row -1    -> row 0 with column n-1-i;   row n    -> row n-1 with column n-1-i
// and beyond a corner (both out) the two rules compose: (-1, -1) -> (n-1, n-1), i.e. the four
// corner texels surround -Y. octahedral_wrap() applies these rules for the neighbours bilinear
// filtering needs (one texel outside the square at most).
#pragma once

#include <cmath>
#include <type_traits>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::conventions {

inline constexpr const char* kOctahedralMappingName = "equal-area-octahedral";

// atan2(y, x) for y, x >= 0 in float, the same operations as trillium_atan2_positive in
// shaders/octahedral_map.glsl: arctan on [0, 1] as x P(x^2), P of degree 8 (a Chebyshev fit,
// |error| < 1e-7 rad in float), mirrored about pi/4 for y > x. The float map uses it instead of
// std::atan2 so that CPU and GLSL agree to rounding whatever the drivers' atan (llvmpipe's is
// off by ~1.5e-6 rad); the double map stays exact.
inline float octahedral_atan2_positive(float y, float x) {
  if (x == 0.0f && y == 0.0f) return 0.0f;
  const bool swap = y > x;
  const float t = swap ? x / y : y / x;
  const float t2 = t * t;
  float p = 2.766283462e-03f;
  p = p * t2 + -1.573124900e-02f;
  p = p * t2 + 4.213762283e-02f;
  p = p * t2 + -7.456854731e-02f;
  p = p * t2 + 1.061837077e-01f;
  p = p * t2 + -1.419779807e-01f;
  p = p * t2 + 1.999187171e-01f;
  p = p * t2 + -3.333303630e-01f;
  p = p * t2 + 1.000000000e+00f;
  const float a = t * p;
  return swap ? 1.57079632679489661923f - a : a;
}

// Unit direction (any non-zero length accepted) -> (u, v) in [0, 1]^2.
template <class Real>
glm::vec<2, Real> octahedral_uv(const glm::vec<3, Real>& dir) {
  // Scaled by the largest component first, so that any finite non-zero length works.
  const Real m = std::fmax(std::fabs(dir.x), std::fmax(std::fabs(dir.y), std::fabs(dir.z)));
  const Real x0 = dir.x / m, y0 = dir.y / m, z0 = dir.z / m;
  const Real len = std::sqrt(x0 * x0 + y0 * y0 + z0 * z0);
  const Real x = x0 / len, y = y0 / len, z = z0 / len;
  // 1 - |y| as (x^2 + z^2) / (1 + |y|): no cancellation near the poles, where 1 - |y| in
  // floating point would lose every digit of r for directions within ~1e-4 rad (float).
  const Real r = std::fmin(std::sqrt((x * x + z * z) / (Real(1) + std::fabs(y))), Real(1));
  const Real half_pi = Real(1.57079632679489661923);
  Real phi;  // [0, pi/2]; 0 when x = z = 0
  if constexpr (std::is_same_v<Real, float>) {
    phi = octahedral_atan2_positive(std::fabs(z), std::fabs(x));
  } else {
    phi = std::atan2(std::fabs(z), std::fabs(x));
  }
  Real b = r * (phi / half_pi);
  Real a = r - b;
  if (y < Real(0)) {
    const Real a0 = a;
    a = Real(1) - b;
    b = Real(1) - a0;
  }
  const Real s = std::copysign(a, x), t = std::copysign(b, z);
  return {(s + Real(1)) * Real(0.5), (t + Real(1)) * Real(0.5)};
}

// octahedral_uv for a direction already of unit length to float rounding (a unit vector turned by
// a rotation): the same formula without the two normalising passes, whose six divisions were a
// third of the lookup mode's frame on the CPU. A length of 1 + e moves (u, v) by O(e).
inline glm::vec2 octahedral_uv_of_unit(const glm::vec3& dir) {
  const float x = dir.x, y = dir.y, z = dir.z;
  const float r = std::fmin(std::sqrt((x * x + z * z) / (1.0f + std::fabs(y))), 1.0f);
  const float phi = octahedral_atan2_positive(std::fabs(z), std::fabs(x));
  float b = r * (phi * 0.636619772367581343076f);  // phi / (pi / 2)
  float a = r - b;
  if (y < 0.0f) {
    const float a0 = a;
    a = 1.0f - b;
    b = 1.0f - a0;
  }
  return {(std::copysign(a, x) + 1.0f) * 0.5f, (std::copysign(b, z) + 1.0f) * 0.5f};
}

// (u, v) in [0, 1]^2 -> unit direction.
template <class Real>
glm::vec<3, Real> octahedral_direction(const glm::vec<2, Real>& uv) {
  const Real s = Real(2) * uv.x - Real(1), t = Real(2) * uv.y - Real(1);
  const Real a = std::fabs(s), b = std::fabs(t);
  const Real e = Real(1) - (a + b);
  const Real r = Real(1) - std::fabs(e);
  const Real quarter_pi = Real(0.785398163397448309616);
  const Real phi = r > Real(0) ? ((b - a) / r + Real(1)) * quarter_pi : quarter_pi;
  const Real y = std::copysign(Real(1) - r * r, e);
  const Real rho = r * std::sqrt(std::fmax(Real(2) - r * r, Real(0)));
  return {std::copysign(std::cos(phi) * rho, s), y, std::copysign(std::sin(phi) * rho, t)};
}

// The texel holding a neighbour (i, j) of an n x n level, i and j in [-1, n]: see "Seams".
inline glm::ivec2 octahedral_wrap(glm::ivec2 p, int n) {
  if (p.x < 0) {
    p.x = -1 - p.x;
    p.y = n - 1 - p.y;
  } else if (p.x >= n) {
    p.x = 2 * n - 1 - p.x;
    p.y = n - 1 - p.y;
  }
  if (p.y < 0) {
    p.y = -1 - p.y;
    p.x = n - 1 - p.x;
  } else if (p.y >= n) {
    p.y = 2 * n - 1 - p.y;
    p.x = n - 1 - p.x;
  }
  return p;
}

// Solid angle of one texel of an n x n level: 4 pi / n^2.
inline double octahedral_texel_solid_angle(int n) {
  return 4.0 * 3.14159265358979323846 / (double(n) * double(n));
}

}  // namespace trillium::conventions
