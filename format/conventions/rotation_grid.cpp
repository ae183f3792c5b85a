#include "format/conventions/rotation_grid.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "format/basis/geodesic_tree.h"
#include "format/container/limits.h"
#include "format/conventions/local_frame.h"

namespace trillium::conventions {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

glm::dmat3 rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(c, s, 0, -s, c, 0, 0, 0, 1);  // columns
}
glm::dmat3 rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
}

// Q(v): columns (t, b, v).
glm::dmat3 axis_frame(const glm::dvec3& v) {
  const glm::dvec3 t = any_perpendicular(v);
  return glm::dmat3(t, glm::cross(v, t), v);
}

double wrap_2pi(double a) {
  a = std::fmod(a, kTwoPi);
  return a < 0 ? a + kTwoPi : a;
}

// Splits a periodic coordinate into two neighbouring steps and the weight of the second.
void periodic_split(double a, uint32_t n, uint32_t* i0, uint32_t* i1, double* f) {
  const double x = wrap_2pi(a) / kTwoPi * n;
  const double fl = std::floor(x);
  *i0 = static_cast<uint32_t>(fl) % n;
  *i1 = (*i0 + 1) % n;
  *f = x - fl;
}

}  // namespace

double rotation_angle_between(const glm::dmat3& a, const glm::dmat3& b) {
  // |A - B|_F = 2 sqrt(2) sin(theta / 2): accurate for small angles, unlike acos of the trace.
  double f = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) f += (a[c][r] - b[c][r]) * (a[c][r] - b[c][r]);
  return 2.0 * std::asin(std::min(1.0, std::sqrt(f) / (2.0 * std::numbers::sqrt2)));
}

RotationGrid RotationGrid::euler(uint32_t na, uint32_t nb, uint32_t ng) {
  if (na < 1 || nb < format::limits::kMinEulerBetaNodes || ng < 1)
    throw std::invalid_argument("euler-zyz grid needs dims >= {1, 2, 1}");
  RotationGrid g;
  g.kind_ = Kind::kEulerZyz;
  g.dims_ = {na, nb, ng};
  return g;
}

RotationGrid RotationGrid::hopf(int depth, uint32_t twists) {
  if (depth < 0 || depth > static_cast<int>(format::limits::kMaxHopfDepth) || twists < 1) {
    throw std::invalid_argument("hopf-icosa grid needs depth 0..6 and >= 1 twist");
  }
  RotationGrid g;
  g.kind_ = Kind::kHopfIcosa;
  g.dims_ = {static_cast<uint32_t>(depth), twists};
  return g;
}

RotationGrid RotationGrid::from_name(const std::string& kind, const std::vector<uint32_t>& dims) {
  if (kind == "euler-zyz") {
    if (dims.size() != 3) throw std::invalid_argument("euler-zyz grid needs 3 dims");
    return euler(dims[0], dims[1], dims[2]);
  }
  if (kind == "hopf-icosa") {
    if (dims.size() != 2) throw std::invalid_argument("hopf-icosa grid needs 2 dims");
    return hopf(static_cast<int>(dims[0]), dims[1]);
  }
  throw std::invalid_argument("unknown rotation grid '" + kind + "' (euler-zyz, hopf-icosa)");
}

std::string RotationGrid::name() const {
  return kind_ == Kind::kEulerZyz ? "euler-zyz" : "hopf-icosa";
}

uint32_t RotationGrid::size() const {
  if (kind_ == Kind::kEulerZyz) return dims_[0] * dims_[1] * dims_[2];
  return basis::GeodesicTree::at_level(static_cast<int>(dims_[0])).vertex_count() * dims_[1];
}

glm::dmat3 RotationGrid::rotation(uint32_t s) const {
  if (kind_ == Kind::kEulerZyz) {
    const uint32_t k = s % dims_[2], j = (s / dims_[2]) % dims_[1], i = s / (dims_[2] * dims_[1]);
    return rot_z(kTwoPi * i / dims_[0]) * rot_y(std::numbers::pi * j / (dims_[1] - 1)) *
           rot_z(kTwoPi * k / dims_[2]);
  }
  const auto& tree = basis::GeodesicTree::at_level(static_cast<int>(dims_[0]));
  const uint32_t v = s / dims_[1], k = s % dims_[1];
  return axis_frame(tree.vertex(v)) * rot_z(kTwoPi * k / dims_[1]);
}

RotationWeights RotationGrid::interpolate(const glm::dmat3& r) const {
  RotationWeights w;
  if (kind_ == Kind::kEulerZyz) {
    // R = Rz(a) Ry(b) Rz(g): third column (cos a sin b, sin a sin b, cos b), third row
    // (-sin b cos g, sin b sin g, cos b). glm is column-major: r[col][row].
    const double cb = std::clamp(r[2][2], -1.0, 1.0);
    const double b = std::acos(cb);
    double a, g;
    if (std::sin(b) < 1e-12) {  // gimbal: only a + g (beta = 0) or a - g (beta = pi) is defined
      a = cb > 0 ? std::atan2(r[0][1], r[0][0]) : std::atan2(-r[0][1], -r[0][0]);
      g = 0.0;
    } else {
      a = std::atan2(r[2][1], r[2][0]);
      g = std::atan2(r[1][2], -r[0][2]);
    }
    uint32_t a0, a1, g0, g1;
    double fa, fg;
    periodic_split(a, dims_[0], &a0, &a1, &fa);
    periodic_split(g, dims_[2], &g0, &g1, &fg);
    const double x = b / std::numbers::pi * (dims_[1] - 1);
    const uint32_t b0 = std::min<uint32_t>(static_cast<uint32_t>(x), dims_[1] - 2), b1 = b0 + 1;
    const double fb = std::clamp(x - b0, 0.0, 1.0);
    const uint32_t ai[2] = {a0, a1}, bi[2] = {b0, b1}, gi[2] = {g0, g1};
    const double aw[2] = {1 - fa, fa}, bw[2] = {1 - fb, fb}, gw[2] = {1 - fg, fg};
    for (int p = 0; p < 2; ++p)
      for (int q = 0; q < 2; ++q)
        for (int t = 0; t < 2; ++t) {
          w.sample[w.count] = (ai[p] * dims_[1] + bi[q]) * dims_[2] + gi[t];
          w.weight[w.count++] = aw[p] * bw[q] * gw[t];
        }
    return w;
  }
  const auto& tree = basis::GeodesicTree::at_level(static_cast<int>(dims_[0]));
  const glm::dvec3 axis = r[2];
  const uint32_t node = tree.locate(axis, tree.depth());
  const glm::dvec3 c[3] = {tree.corner(node, 0), tree.corner(node, 1), tree.corner(node, 2)};
  // Barycentrics of the axis' gnomonic projection onto the triangle's plane.
  const glm::dvec3 n = glm::cross(c[1] - c[0], c[2] - c[0]);
  const glm::dvec3 p = axis * (glm::dot(n, c[0]) / glm::dot(n, axis));
  double bw[3];
  for (int k = 0; k < 3; ++k) {
    bw[k] = glm::dot(glm::cross(c[(k + 1) % 3] - p, c[(k + 2) % 3] - p), n) / glm::dot(n, n);
    bw[k] = std::max(0.0, bw[k]);
  }
  const double sum = bw[0] + bw[1] + bw[2];
  const uint32_t m = dims_[1];
  for (int k = 0; k < 3; ++k) {
    const uint32_t v = tree.corners(node)[k];
    // This vertex's own twist: Q(v)^T R is close to Rz(psi) when the axis is near v.
    const glm::dmat3 d = glm::transpose(axis_frame(tree.vertex(v))) * r;
    const double psi = std::atan2(d[0][1], d[0][0]);
    uint32_t k0, k1;
    double f;
    periodic_split(psi, m, &k0, &k1, &f);
    w.sample[w.count] = v * m + k0;
    w.weight[w.count++] = bw[k] / sum * (1 - f);
    w.sample[w.count] = v * m + k1;
    w.weight[w.count++] = bw[k] / sum * f;
  }
  return w;
}

RotationWeights RotationGrid::nearest(const glm::dmat3& r) const {
  const RotationWeights all = interpolate(r);
  // The nearest among the interpolation candidates, by rotation angle (exact for the Euler grid's
  // cell corners and the Hopf cell's six samples).
  RotationWeights w;
  double best = INFINITY;
  for (int i = 0; i < all.count; ++i) {
    const double a = rotation_angle_between(rotation(all.sample[i]), r);
    if (a < best) best = a, w.sample[0] = all.sample[i];
  }
  w.count = 1;
  w.weight[0] = 1.0;
  return w;
}

double RotationGrid::covering_radius(int trials) const {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g;
  double worst = 0;
  for (int i = 0; i < trials; ++i) {
    const glm::dquat q = glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng)));
    const glm::dmat3 r = glm::mat3_cast(q);
    const RotationWeights w = nearest(r);
    worst = std::max(worst, rotation_angle_between(rotation(w.sample[0]), r));
  }
  return worst;
}

}  // namespace trillium::conventions
