#include "runtime/scene/level_maps.h"

#include <stdexcept>

#include "format/basis/haar_basis.h"
#include "format/basis/tree_shape.h"

namespace trillium::runtime {

std::vector<uint32_t> wavelet_level_map(int from_level, int to_level) {
  if (from_level <= 0) return {};
  const basis::TreeShape from{from_level - 1};
  const basis::TreeShape to{to_level > 0 ? to_level - 1 : 0};
  std::vector<uint32_t> map(from.node_count(), 0xffffffffu);
  for (uint32_t w = 0; w < from.node_count(); ++w) {
    const basis::NodePath p = basis::decode_node(from, w);
    if (p.depth < to_level) map[w] = basis::encode_node(to, p);
  }
  return map;
}

std::vector<float> leaf_scaling_at(const basis::SparseWaveletsF& f, int f_level, int p) {
  if (p > f_level)
    throw std::invalid_argument("leaf_scaling_at: target level above the function's");
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(p);
  std::vector<double> dense(hb.size(), 0.0);
  for (int r = 0; r < basis::kRootCount; ++r) dense[size_t(r)] = f.roots[size_t(r)];
  const basis::TreeShape from{f_level > 0 ? f_level - 1 : 0};
  const basis::TreeShape to{p > 0 ? p - 1 : 0};
  for (size_t j = 0; j < f.nodes.size(); ++j) {
    const basis::NodePath path = basis::decode_node(from, f.nodes[j]);
    if (path.depth >= p) continue;
    const uint32_t w = basis::encode_node(to, path);
    for (int l = 0; l < 3; ++l)
      dense[basis::kRootCount + 3 * size_t(w) + size_t(l)] = f.details[j][size_t(l)];
  }
  std::vector<double> leaf(hb.size());
  hb.inverse(dense, leaf);
  return std::vector<float>(leaf.begin(), leaf.end());
}

}  // namespace trillium::runtime
