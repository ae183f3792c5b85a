// The basis tables the shaders read (shaders/gpu_layout.h), built on the CPU from
// basis::HaarBasis and uploaded once per level.
//
//   nodes    TrilliumHaarNode per wavelet id: psi, child weights a_i / A, the 10 distinct
//            entries of the symmetric T_lmn, the node's tree id and child span (112 B each)
//   lookup   TrilliumLookupNode per wavelet id: the four children's centre directions and solid
//            angles, for the per-pixel lookup strategy (64 B each; optional)
//   roots    TrilliumBasisInfo + 20 TrilliumRootNode (656 B)
//   locate   vec4[]: point location in the local basis frame, as basis::GeodesicTree::locate
//            tests it, and the roots' children for their means (TRILLIUM_BINDING_LOCATE,
//            shaders/gpu_layout.h has the regions; shaders/render/render_light.glsl reads them):
//            float; 48 B per wavelet + 2240 B; the lookup strategy only
//
// Every float is the one the CPU float forms of tests/support use (HaarBasis::nodes_f() and the
// same float expressions), so GLSL and CPU read identical inputs. T is stored once per sorted
// index (l <= m <= n); it is symmetric because each entry is sum_i W_il W_im W_in / sqrt(a_i),
// a product of commuting factors, and tests/runtime/gpu checks the 27 computed entries agree
// with the 10 stored to rounding. Memory per level L: (112 + 64) B x (20 (4^L - 1) / 3)
// wavelets + 656 B, and the locate table's 48 B x wavelets + 2240 B (with lookup; 112 B per wavelet
// + 656 B without).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "format/basis/haar_basis.h"
#include "runtime/gl/resources.h"
#include "shaders/gpu_layout.h"

namespace trillium::gpu {

struct BasisTables {
  int level = 0;
  TrilliumBasisInfo info{};
  std::array<TrilliumRootNode, basis::kRootCount> roots{};
  std::vector<TrilliumHaarNode> nodes;     // by wavelet id
  std::vector<TrilliumLookupNode> lookup;  // by wavelet id
  std::vector<vec4> locate;                // see above

  size_t node_bytes() const { return nodes.size() * sizeof(TrilliumHaarNode); }
  size_t lookup_bytes() const { return lookup.size() * sizeof(TrilliumLookupNode); }
  size_t locate_bytes() const { return locate.size() * sizeof(vec4); }
  static constexpr size_t root_bytes() {
    return sizeof(TrilliumBasisInfo) + basis::kRootCount * sizeof(TrilliumRootNode);
  }
};

BasisTables build_basis_tables(const basis::HaarBasis& basis);

// T_lmn (l, m, n in 0..2) as the shaders read it from the 10 stored entries.
float stored_t(const TrilliumHaarNode& node, int l, int m, int n);

// The tables in GL buffers.
class GpuBasisTables {
 public:
  // with_lookup = false skips the lookup table (modes that never call the lookup form).
  explicit GpuBasisTables(const BasisTables& tables, bool with_lookup = true);

  // Binds nodes, lookup (if present) and roots to their TRILLIUM_BINDING_* points.
  void bind() const;
  int level() const { return level_; }
  // GPU memory of the three buffers (level 0 has no wavelets; its node buffers hold 16 bytes).
  size_t bytes() const { return nodes_.size() + lookup_.size() + locate_.size() + roots_.size(); }
  size_t node_bytes() const { return nodes_.size(); }
  size_t lookup_bytes() const { return lookup_.size() + locate_.size(); }
  size_t root_bytes() const { return roots_.size(); }

 private:
  int level_ = 0;
  gl::Buffer nodes_, lookup_, locate_, roots_;
};

}  // namespace trillium::gpu
