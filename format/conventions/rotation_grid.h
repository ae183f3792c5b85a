// Grids of rotations for the lighting table (the paper's strategy, docs/design.md §4): the
// environment pre-rotated into sampled frames. A rotation R maps local directions (the texel's
// frame, +Z the normal) to world directions; table entry s holds L_s(w) = L(R_s w).
//
//   "euler-zyz" dims {Na, Nb, Ng}: R = Rz(alpha) Ry(beta) Rz(gamma),
//       alpha_i = 2 pi i / Na, beta_j = pi j / (Nb - 1), gamma_k = 2 pi k / Ng,
//       sample index s = (i * Nb + j) * Ng + k. The paper's uniform grid over Euler angles.
//   "hopf-icosa" dims {D, M}: R = Q(v) Rz(psi), v the vertices of the geodesic tree of depth D
//       (format/basis, 10 * 4^D + 2 of them, near-uniform on the sphere), psi_k = 2 pi k / M, and
//       Q(v) the rotation with columns (t, b, v), (t, b) = any_perpendicular(v) and v x t
//       (format/conventions/local_frame.h). Uniform axis x uniform twist is the Haar measure, so
//       the samples cover SO(3) near-uniformly (after Yershova et al. 2010's Hopf grids).
//       s = vertex * M + k.
//
// Lookup of an arbitrary R: `nearest` gives one sample; `interpolate` gives up to 8 weighted
// samples (euler: trilinear in the angles; hopf: barycentric over the axis' geodesic triangle
// times linear in each vertex's own twist), weights summing to 1.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>

namespace trillium::conventions {

struct RotationWeights {
  int count = 0;
  std::array<uint32_t, 8> sample{};
  std::array<double, 8> weight{};
};

class RotationGrid {
 public:
  enum class Kind { kEulerZyz, kHopfIcosa };

  static RotationGrid euler(uint32_t na, uint32_t nb, uint32_t ng);
  static RotationGrid hopf(int depth, uint32_t twists);
  // kind "euler-zyz" or "hopf-icosa"; throws std::invalid_argument on bad names or dimensions.
  static RotationGrid from_name(const std::string& kind, const std::vector<uint32_t>& dims);

  Kind kind() const { return kind_; }
  std::string name() const;
  const std::vector<uint32_t>& dims() const { return dims_; }
  uint32_t size() const;

  glm::dmat3 rotation(uint32_t s) const;
  RotationWeights nearest(const glm::dmat3& r) const;
  RotationWeights interpolate(const glm::dmat3& r) const;

  // Largest angle (radians) between a rotation and its nearest sample, estimated over random
  // rotations: the grid's covering radius, for the trade-off reports.
  double covering_radius(int trials = 20000) const;

 private:
  Kind kind_ = Kind::kEulerZyz;
  std::vector<uint32_t> dims_;
};

// Angle of the rotation a^T b (radians, in [0, pi]).
double rotation_angle_between(const glm::dmat3& a, const glm::dmat3& b);

}  // namespace trillium::conventions
