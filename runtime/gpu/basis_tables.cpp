#include "runtime/gpu/basis_tables.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/geometric.hpp>

namespace trillium::gpu {

BasisTables build_basis_tables(const basis::HaarBasis& b) {
  const basis::GeodesicTree& tree = b.tree();
  const basis::TreeShape wshape = b.wavelet_shape();
  BasisTables t;
  t.level = b.level();
  t.info.level = static_cast<uint>(b.level());
  t.info.wavelet_count = b.wavelet_count();
  t.info.wavelet_root_span = b.level() > 0 ? wshape.subtree_size(0) : 0;
  t.info.tree_root_span = tree.shape().subtree_size(0);
  for (int r = 0; r < basis::kRootCount; ++r) {
    const uint32_t root = tree.shape().root_id(r);
    const glm::dvec3 c = tree.centre(root);
    TrilliumRootNode& n = t.roots[static_cast<size_t>(r)];
    n.centre_area = vec4(glm::vec3(c), static_cast<float>(tree.area(root)));
    // As triple_product.h: float(1 / sqrt(double area)).
    n.inv_sqrt_area = static_cast<float>(1.0 / std::sqrt(tree.area(root)));
    n.tree_node = root;
  }
  t.locate.reserve(TRILLIUM_LOCATE_INNER + 3 * b.wavelet_count());
  for (int r = 0; r < basis::kRootCount; ++r) {
    for (int k = 0; k < 3; ++k) t.locate.emplace_back(glm::vec3(tree.root_edge_normal(r, k)), 0.0f);
  }
  // The roots' children exist at every level, in the tree of depth >= 1.
  const basis::GeodesicTree& one = basis::GeodesicTree::at_level(std::max(b.level(), 1));
  for (int r = 0; r < basis::kRootCount; ++r) {
    const uint32_t root = one.shape().root_id(r);
    for (int c = 0; c < 4; ++c) {
      const uint32_t child = one.child(root, c);
      t.locate.emplace_back(glm::vec3(glm::normalize(one.centre(child))),
                            static_cast<float>(one.area(child)));
    }
  }
  for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
    for (int k = 0; k < 3; ++k) t.locate.emplace_back(glm::vec3(tree.inner_normal(w, k)), 0.0f);
  }
  const auto nodes_f = b.nodes_f();
  t.nodes.resize(b.wavelet_count());
  t.lookup.resize(b.wavelet_count());
  for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
    const basis::HaarNodeF& f = nodes_f[w];
    const basis::HaarNode& d = b.node(w);
    TrilliumHaarNode& g = t.nodes[w];
    for (int i = 0; i < 4; ++i) {
      // The CPU lookup form computes child_area / area in float; so does this.
      const float weight = f.child_area[i] / f.area;
      g.psi[i] = vec4(f.psi[i][0], f.psi[i][1], f.psi[i][2], weight);
    }
    // The 10 distinct entries, each taken at its sorted index from the double table.
    auto T = [&](int l, int m, int n) { return static_cast<float>(d.t[l][m][n]); };
    g.t_a = vec4(T(0, 0, 0), T(0, 0, 1), T(0, 0, 2), T(0, 1, 1));
    g.t_b = vec4(T(0, 1, 2), T(0, 2, 2), T(1, 1, 1), T(1, 1, 2));
    g.t_122 = T(1, 2, 2);
    g.t_222 = T(2, 2, 2);
    const uint32_t node = b.tree_node_of_wavelet(w);
    const int depth = tree.node_depth(node);
    g.tree_node = node;
    g.child_span = wshape.subtree_size(depth + 1);
    TrilliumLookupNode& l = t.lookup[w];
    for (int i = 0; i < 4; ++i) {
      const uint32_t child = tree.child(node, i);
      l.child[i] = vec4(glm::vec3(glm::normalize(tree.centre(child))), f.child_area[i]);
    }
  }
  return t;
}

float stored_t(const TrilliumHaarNode& node, int l, int m, int n) {
  int k[3] = {l, m, n};
  std::sort(k, k + 3);
  const int key = k[0] * 100 + k[1] * 10 + k[2];
  switch (key) {
    case 0:
      return node.t_a.x;
    case 1:
      return node.t_a.y;
    case 2:
      return node.t_a.z;
    case 11:
      return node.t_a.w;
    case 12:
      return node.t_b.x;
    case 22:
      return node.t_b.y;
    case 111:
      return node.t_b.z;
    case 112:
      return node.t_b.w;
    case 122:
      return node.t_122;
    default:
      return node.t_222;  // 222
  }
}

namespace {

template <class T>
gl::Buffer upload(const std::vector<T>& data, const char* label) {
  if (data.empty()) return gl::Buffer(16, 0, nullptr, label);  // level 0: no wavelets
  return gl::Buffer(data.size() * sizeof(T), 0, data.data(), label);
}

}  // namespace

GpuBasisTables::GpuBasisTables(const BasisTables& t, bool with_lookup) : level_(t.level) {
  nodes_ = upload(t.nodes, "basis nodes");
  if (with_lookup) {
    lookup_ = upload(t.lookup, "basis lookup nodes");
    locate_ = upload(t.locate, "basis point location");
  }
  std::vector<std::byte> roots(BasisTables::root_bytes());
  std::memcpy(roots.data(), &t.info, sizeof(t.info));
  std::memcpy(roots.data() + sizeof(t.info), t.roots.data(), sizeof(t.roots));
  roots_ = gl::Buffer(roots.size(), 0, roots.data(), "basis roots");
}

void GpuBasisTables::bind() const {
  nodes_.bind_storage(TRILLIUM_BINDING_HAAR_NODES);
  if (lookup_) lookup_.bind_storage(TRILLIUM_BINDING_LOOKUP_NODES);
  if (locate_) locate_.bind_storage(TRILLIUM_BINDING_LOCATE);
  roots_.bind_storage(TRILLIUM_BINDING_BASIS_ROOTS);
}

}  // namespace trillium::gpu
