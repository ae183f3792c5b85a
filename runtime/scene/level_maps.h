// Moving coefficients between basis levels of the same hierarchy (format/basis/tree_shape.h):
// the wavelet numbering depends on the level (it is the node numbering of the tree of depth
// level - 1), so a node keeps its path, not its id.
#pragma once

#include <cstdint>
#include <vector>

#include "format/basis/sparse_wavelets.h"

namespace trillium::runtime {

// For every wavelet id of `from_level`: its id at `to_level`, or 0xffffffff when its depth is
// >= to_level (a node too fine for the coarser level).
std::vector<uint32_t> wavelet_level_map(int from_level, int to_level);

// The leaf scaling coefficients (c_t = sqrt(a_t) mean_t) at level p of the L2 projection onto
// level p of a function given at level f_level >= p: its roots and the wavelets of depth < p,
// synthesised in double and rounded once to float.
std::vector<float> leaf_scaling_at(const basis::SparseWaveletsF& f, int f_level, int p);

}  // namespace trillium::runtime
