#include "format/basis/geodesic_tree.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "format/basis/icosahedron.h"
#include "format/basis/spherical_triangle.h"

namespace trillium::basis {
namespace {

using LdVec = std::array<long double, 3>;

LdVec normalized_sum(const LdVec& a, const LdVec& b) {
  const LdVec s = {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
  const long double inv = 1.0L / std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  return {s[0] * inv, s[1] * inv, s[2] * inv};
}

// Builds nodes in pre-order; vertices are shared through an edge -> midpoint map.
struct Builder {
  TreeShape shape;
  std::vector<LdVec> ld_vertices;
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoints;
  std::vector<std::array<uint32_t, 3>>* corners;
  std::vector<uint8_t>* depth;

  uint32_t midpoint(uint32_t a, uint32_t b) {
    const auto key = std::minmax(a, b);
    auto [it, inserted] = midpoints.try_emplace(key, static_cast<uint32_t>(ld_vertices.size()));
    if (inserted) ld_vertices.push_back(normalized_sum(ld_vertices[a], ld_vertices[b]));
    return it->second;
  }

  void build(uint32_t id, int d, std::array<uint32_t, 3> c) {
    (*corners)[id] = c;
    (*depth)[id] = static_cast<uint8_t>(d);
    if (d == shape.depth) return;
    const uint32_t ab = midpoint(c[0], c[1]);
    const uint32_t bc = midpoint(c[1], c[2]);
    const uint32_t ca = midpoint(c[2], c[0]);
    const std::array<std::array<uint32_t, 3>, 4> kids = {
        {{c[0], ab, ca}, {ab, c[1], bc}, {ca, bc, c[2]}, {bc, ca, ab}}};
    for (int k = 0; k < 4; ++k) build(shape.child_id(id, d, k), d + 1, kids[k]);
  }
};

// Exactly the arithmetic of orient(u, v, .): the cross product u x v.
glm::dvec3 edge_normal(const glm::dvec3& u, const glm::dvec3& v) {
  return {u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
}
double side(const glm::dvec3& normal, const glm::dvec3& p) {
  return p.x * normal.x + p.y * normal.y + p.z * normal.z;
}

// Scales d by a power of two so that its largest component lies in [1, 2): exact, so every
// orientation sign is unchanged, and denormal or huge inputs cannot under- or overflow.
bool normalize_scale(glm::dvec3& d) {
  if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z)) return false;
  const double m = std::fmax(std::fabs(d.x), std::fmax(std::fabs(d.y), std::fabs(d.z)));
  if (m == 0.0) return false;
  int e = 0;
  std::frexp(m, &e);  // m = f * 2^e, f in [0.5, 1)
  d = glm::dvec3(std::ldexp(d.x, 1 - e), std::ldexp(d.y, 1 - e), std::ldexp(d.z, 1 - e));
  return true;
}

}  // namespace

GeodesicTree::GeodesicTree(int depth) : shape_{depth} {
  if (depth < 0 || depth > kMaxLevel) {
    throw std::invalid_argument("geodesic tree depth " + std::to_string(depth) + " outside 0.." +
                                std::to_string(kMaxLevel));
  }
  const uint32_t n = shape_.node_count();
  corners_.resize(n);
  depth_.resize(n);
  Builder b{shape_, {}, {}, &corners_, &depth_};
  for (int k = 0; k < 12; ++k) b.ld_vertices.push_back(icosahedron_vertex(k));
  for (int r = 0; r < kRootCount; ++r) {
    const auto& f = kIcosahedronFaces[r];
    b.build(shape_.root_id(r), 0, {f[0], f[1], f[2]});
  }
  vertices_.reserve(b.ld_vertices.size());
  for (const LdVec& v : b.ld_vertices) {
    vertices_.emplace_back(static_cast<double>(v[0]), static_cast<double>(v[1]),
                           static_cast<double>(v[2]));
  }
  area_.resize(n);
  for (uint32_t i = 0; i < n; ++i) area_[i] = solid_angle(corner(i, 0), corner(i, 1), corner(i, 2));
  leaf_nodes_.reserve(shape_.leaf_count());
  for (uint32_t i = 0; i < n; ++i) {
    if (depth_[i] == depth) leaf_nodes_.push_back(i);  // pre-order visits leaves in leaf order
  }
  for (int r = 0; r < kRootCount; ++r) {
    const uint32_t id = shape_.root_id(r);
    for (int k = 0; k < 3; ++k) {
      root_edge_normals_[r][k] = edge_normal(corner(id, k), corner(id, (k + 1) % 3));
    }
  }
  inner_normals_.reserve(shape_.internal_count());
  for (uint32_t i = 0; i < n; ++i) {  // pre-order: internal nodes come in wavelet-id order
    if (depth_[i] == depth) continue;
    const uint32_t mid = child(i, 3);  // (m_bc, m_ca, m_ab)
    const glm::dvec3 m_bc = corner(mid, 0), m_ca = corner(mid, 1), m_ab = corner(mid, 2);
    inner_normals_.push_back(
        {{edge_normal(m_ca, m_ab), edge_normal(m_ab, m_bc), edge_normal(m_bc, m_ca)}});
  }
  leaf_areas_.resize(leaf_nodes_.size());
  for (size_t i = 0; i < leaf_nodes_.size(); ++i) leaf_areas_[i] = area_[leaf_nodes_[i]];
}

const GeodesicTree& GeodesicTree::at_level(int depth) {
  static std::mutex mutex;
  static std::unique_ptr<GeodesicTree> cache[kMaxLevel + 1];
  if (depth < 0 || depth > kMaxLevel) {
    throw std::invalid_argument("geodesic tree depth " + std::to_string(depth) + " outside 0.." +
                                std::to_string(kMaxLevel));
  }
  std::lock_guard lock(mutex);
  if (!cache[depth]) cache[depth] = std::make_unique<GeodesicTree>(depth);
  return *cache[depth];
}

glm::dvec3 GeodesicTree::centre(uint32_t node) const {
  const glm::dvec3 s = corner(node, 0) + corner(node, 1) + corner(node, 2);
  return s / std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
}

uint32_t GeodesicTree::leaf_index(uint32_t node) const {
  return leaf_index_of(shape_, decode_node(shape_, node));
}

// Descends from the roots to `level`, calling visit(k) with each child digit taken.
template <class Visit>
uint32_t GeodesicTree::descend(const glm::dvec3& d, int level, int* root_out, Visit&& visit) const {
  // Root: the first face whose three edge tests pass; if rounding leaves a direction outside all
  // of them (possible only within an ulp of an edge or vertex), the face it is least outside of.
  int root = -1, best_root = 0;
  double best = -INFINITY;
  for (int r = 0; r < kRootCount; ++r) {
    const auto& e = root_edge_normals_[r];
    const double m = std::fmin(side(e[0], d), std::fmin(side(e[1], d), side(e[2], d)));
    if (m >= 0.0) {
      root = r;
      break;
    }
    if (m > best) best = m, best_root = r;
  }
  if (root < 0) root = best_root;
  *root_out = root;
  uint32_t node = shape_.root_id(root);
  uint32_t wavelet = shape_.depth > 0 ? TreeShape{shape_.depth - 1}.root_id(root) : 0;
  const TreeShape wshape{shape_.depth > 0 ? shape_.depth - 1 : 0};
  for (int lv = 0; lv < level; ++lv) {
    const auto& n = inner_normals_[wavelet];
    int k = 3;
    if (side(n[0], d) < 0.0) {
      k = 0;
    } else if (side(n[1], d) < 0.0) {
      k = 1;
    } else if (side(n[2], d) < 0.0) {
      k = 2;
    }
    visit(k);
    node = shape_.child_id(node, lv, k);
    if (lv + 1 < shape_.depth) wavelet = wshape.child_id(wavelet, lv, k);
  }
  return node;
}

uint32_t GeodesicTree::locate(const glm::dvec3& dir, int level) const {
  glm::dvec3 d = dir;
  if (level < 0 || level > shape_.depth || !normalize_scale(d)) return kInvalidNode;
  int root = 0;
  return descend(d, level, &root, [](int) {});
}

uint32_t GeodesicTree::locate_leaf(const glm::dvec3& dir) const {
  glm::dvec3 d = dir;
  if (!normalize_scale(d)) return kInvalidNode;
  int root = 0;
  uint64_t path = 0;
  descend(d, shape_.depth, &root, [&](int k) { path = path * 4 + static_cast<uint64_t>(k); });
  return static_cast<uint32_t>(static_cast<uint64_t>(root) * pow4(shape_.depth) + path);
}

}  // namespace trillium::basis
