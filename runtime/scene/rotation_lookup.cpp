#include "runtime/scene/rotation_lookup.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <glm/geometric.hpp>

#include "format/basis/geodesic_tree.h"
#include "format/conventions/local_frame.h"
#include "runtime/scene/float_math.h"

namespace trillium::runtime {
namespace {

using Kind = conventions::RotationGrid::Kind;

constexpr float kTwoPi = 6.28318530717958647692f;
constexpr float kPi = 3.14159265358979323846f;

glm::dvec3 cross_exact(const glm::dvec3& u, const glm::dvec3& v) {
  // GeodesicTree's edge_normal(): the same arithmetic, so the float tables round the same doubles.
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}

glm::vec4 v4(const glm::dvec3& v) {
  return glm::vec4(glm::vec3(v), 0.0f);
}

float side(const glm::vec4& n, const glm::vec3& d) {
  return d.x * n.x + d.y * n.y + d.z * n.z;
}

// (i0, i1, weight of i1) of a periodic coordinate on n steps (render_rotation.glsl's twin).
void periodic_split(float a, uint32_t n, uint32_t* i0, uint32_t* i1, float* f) {
  a = a - kTwoPi * std::floor(a / kTwoPi);
  const float x = a / kTwoPi * float(n);
  const float fl = std::floor(x);
  *i0 = static_cast<uint32_t>(fl) % n;
  *i1 = (*i0 + 1u) % n;
  *f = x - fl;
}

RotationBlend euler_interpolate(const RotationTables& t, const glm::mat3& r) {
  RotationBlend w;
  const float cb = std::clamp(r[2][2], -1.0f, 1.0f);
  const float sb = std::sqrt(r[2][0] * r[2][0] + r[2][1] * r[2][1]);
  const float b = atan2f_poly(sb, cb);
  float a, g;
  if (sb < 1e-6f) {
    a = cb > 0.0f ? atan2f_poly(r[0][1], r[0][0]) : atan2f_poly(-r[0][1], -r[0][0]);
    g = 0.0f;
  } else {
    a = atan2f_poly(r[2][1], r[2][0]);
    g = atan2f_poly(r[1][2], -r[0][2]);
  }
  uint32_t a0, a1, g0, g1;
  float fa, fg;
  periodic_split(a, t.dims[0], &a0, &a1, &fa);
  periodic_split(g, t.dims[2], &g0, &g1, &fg);
  const float x = b / kPi * float(t.dims[1] - 1u);
  const uint32_t b0 = std::min(static_cast<uint32_t>(std::max(x, 0.0f)), t.dims[1] - 2u);
  const uint32_t b1 = b0 + 1u;
  const float fb = std::clamp(x - float(b0), 0.0f, 1.0f);
  const uint32_t ai[2] = {a0, a1}, bi[2] = {b0, b1}, gi[2] = {g0, g1};
  const float aw[2] = {1.0f - fa, fa}, bw[2] = {1.0f - fb, fb}, gw[2] = {1.0f - fg, fg};
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      for (int s = 0; s < 2; ++s) {
        w.sample[w.count] = (ai[p] * t.dims[1] + bi[q]) * t.dims[2] + gi[s];
        w.weight[w.count++] = aw[p] * bw[q] * gw[s];
      }
    }
  }
  return w;
}

uint32_t hopf_locate(const RotationTables& t, const glm::vec3& d) {
  const int depth = static_cast<int>(t.dims[0]);
  int root = -1, best_root = 0;
  float best = -3.402823466e+38f;
  for (int r = 0; r < 20; ++r) {
    const uint32_t e = t.root_edges + 3u * uint32_t(r);
    const float m = std::min(side(t.records[e], d),
                             std::min(side(t.records[e + 1], d), side(t.records[e + 2], d)));
    if (m >= 0.0f) {
      root = r;
      break;
    }
    if (m > best) best = m, best_root = r;
  }
  if (root < 0) root = best_root;
  // Wavelet ids (internal nodes) in the tree of depth D - 1; leaf index = root 4^D + path.
  const basis::TreeShape wshape{depth > 0 ? depth - 1 : 0};
  uint32_t wavelet = depth > 0 ? wshape.root_id(root) : 0u;
  uint32_t leaf = static_cast<uint32_t>(root);
  for (int lv = 0; lv < depth; ++lv) {
    const uint32_t n = t.inner + 3u * wavelet;
    uint32_t k = 3u;
    if (side(t.records[n], d) < 0.0f) {
      k = 0u;
    } else if (side(t.records[n + 1], d) < 0.0f) {
      k = 1u;
    } else if (side(t.records[n + 2], d) < 0.0f) {
      k = 2u;
    }
    leaf = leaf * 4u + k;
    if (lv + 1 < depth) wavelet = wshape.child_id(wavelet, lv, static_cast<int>(k));
  }
  return leaf;
}

RotationBlend hopf_interpolate(const RotationTables& t, const glm::mat3& r) {
  RotationBlend w;
  const glm::vec3 axis = r[2];
  const uint32_t leaf = hopf_locate(t, axis);
  const glm::vec4 lc = t.records[t.leaf_corners + leaf];
  const uint32_t corner[3] = {std::bit_cast<uint32_t>(lc.x), std::bit_cast<uint32_t>(lc.y),
                              std::bit_cast<uint32_t>(lc.z)};
  glm::vec3 c[3];
  for (int k = 0; k < 3; ++k) c[k] = glm::vec3(t.records[t.vertex_frames + 3u * corner[k] + 2u]);
  const glm::vec3 e1 = c[1] - c[0], e2 = c[2] - c[0];
  const glm::vec3 n = glm::cross(e1, e2);
  const glm::vec3 p = axis * (glm::dot(n, c[0]) / glm::dot(n, axis));
  const float nn = glm::dot(n, n);
  float bw[3];
  for (int k = 0; k < 3; ++k) {
    bw[k] = glm::dot(glm::cross(c[(k + 1) % 3] - p, c[(k + 2) % 3] - p), n) / nn;
    bw[k] = std::max(0.0f, bw[k]);
  }
  const float sum = bw[0] + bw[1] + bw[2];
  const uint32_t m = t.dims[1];
  for (int k = 0; k < 3; ++k) {
    const uint32_t f0 = t.vertex_frames + 3u * corner[k];
    const glm::vec3 tv = glm::vec3(t.records[f0]), bv = glm::vec3(t.records[f0 + 1]);
    const float psi = atan2f_poly(glm::dot(bv, r[0]), glm::dot(tv, r[0]));
    uint32_t k0, k1;
    float f;
    periodic_split(psi, m, &k0, &k1, &f);
    const float base = sum > 0.0f ? bw[k] / sum : (k == 0 ? 1.0f : 0.0f);
    w.sample[w.count] = corner[k] * m + k0;
    w.weight[w.count++] = base * (1.0f - f);
    w.sample[w.count] = corner[k] * m + k1;
    w.weight[w.count++] = base * f;
  }
  return w;
}

}  // namespace

RotationTables build_rotation_tables(const conventions::RotationGrid& grid) {
  RotationTables t;
  t.kind = grid.kind();
  for (size_t i = 0; i < grid.dims().size() && i < 3; ++i) t.dims[i] = grid.dims()[i];
  t.samples = grid.size();
  t.records.reserve(size_t(t.samples) * 3);
  for (uint32_t s = 0; s < t.samples; ++s) {
    const glm::dmat3 r = grid.rotation(s);
    for (int c = 0; c < 3; ++c) t.records.push_back(v4(r[c]));
  }
  if (t.kind != Kind::kHopfIcosa) return t;
  const auto& tree = basis::GeodesicTree::at_level(static_cast<int>(t.dims[0]));
  t.root_edges = static_cast<uint32_t>(t.records.size());
  for (int r = 0; r < 20; ++r) {
    const uint32_t id = tree.shape().root_id(r);
    for (int k = 0; k < 3; ++k) {
      t.records.push_back(v4(cross_exact(tree.corner(id, k), tree.corner(id, (k + 1) % 3))));
    }
  }
  t.inner = static_cast<uint32_t>(t.records.size());
  for (uint32_t i = 0; i < tree.node_count(); ++i) {  // pre-order: internal nodes in wavelet order
    if (tree.node_depth(i) == tree.depth()) continue;
    const uint32_t mid = tree.child(i, 3);  // (m_bc, m_ca, m_ab)
    const glm::dvec3 m_bc = tree.corner(mid, 0), m_ca = tree.corner(mid, 1),
                     m_ab = tree.corner(mid, 2);
    t.records.push_back(v4(cross_exact(m_ca, m_ab)));
    t.records.push_back(v4(cross_exact(m_ab, m_bc)));
    t.records.push_back(v4(cross_exact(m_bc, m_ca)));
  }
  t.leaf_corners = static_cast<uint32_t>(t.records.size());
  for (uint32_t leaf = 0; leaf < tree.leaf_count(); ++leaf) {
    const auto& c = tree.corners(tree.leaf_node(leaf));
    t.records.emplace_back(std::bit_cast<float>(c[0]), std::bit_cast<float>(c[1]),
                           std::bit_cast<float>(c[2]), 0.0f);
  }
  t.vertex_frames = static_cast<uint32_t>(t.records.size());
  for (uint32_t v = 0; v < tree.vertex_count(); ++v) {
    const glm::dvec3 axis = tree.vertex(v);
    const glm::dvec3 tv = conventions::any_perpendicular(axis);
    t.records.push_back(v4(tv));
    t.records.push_back(v4(glm::cross(axis, tv)));
    t.records.push_back(v4(axis));
  }
  return t;
}

RotationBlend rotation_lookup(const RotationTables& t, const glm::mat3& r, bool interpolate) {
  const RotationBlend all =
      t.kind == Kind::kEulerZyz ? euler_interpolate(t, r) : hopf_interpolate(t, r);
  if (interpolate) return all;
  RotationBlend w;
  float best = -3.402823466e+38f;
  w.sample[0] = all.sample[0];
  for (int i = 0; i < all.count; ++i) {
    const uint32_t s = 3u * all.sample[i];
    const float trace = glm::dot(glm::vec3(t.records[s]), r[0]) +
                        glm::dot(glm::vec3(t.records[s + 1]), r[1]) +
                        glm::dot(glm::vec3(t.records[s + 2]), r[2]);
    if (trace > best) best = trace, w.sample[0] = all.sample[i];
  }
  w.count = 1;
  w.weight[0] = 1.0f;
  return w;
}

}  // namespace trillium::runtime
