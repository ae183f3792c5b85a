// The GPU sparse-set layout of runtime/gpu/sparse_set.h planned from a set's shape alone, so a
// renderer can allocate the whole buffer before the bands are read and stream each band into its
// word range as it arrives (coarse to fine). plan_sparse_set() gives the header and word ranges
// that gpu::layout_coefficient_set() would give for the complete set (tests/runtime/scene checks
// they are identical), with the roots and scales filled in and every band region zero;
// band_words() gives a band's words exactly as layout_coefficient_set() writes them.
#pragma once

#include <cstdint>
#include <vector>

#include "format/container/coefficient_set.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/scene/resident_scene.h"

namespace trillium::runtime {

// head: the set's level, item count, encoding, dense flag, roots and scales (its bands, if any,
// are ignored). shapes: every band of the complete set. header.band_count is 0.
gpu::SparseSetLayout plan_sparse_set(const format::CoefficientSet& head,
                                     const std::vector<BandShape>& shapes);

// Band b's words (offsets, node ids, codes; a dense band's ids once). Throws ResidentSceneError
// when the band does not have the planned shape.
std::vector<uint32_t> band_words(const gpu::SparseSetLayout& layout, int b,
                                 const format::CoefficientBand& band);

// Copies band b into layout.words (the band's range).
void fill_band(gpu::SparseSetLayout& layout, int b, const format::CoefficientBand& band);

// Shapes of a set's bands (from the set itself).
std::vector<BandShape> band_shapes(const format::CoefficientSet& set);

}  // namespace trillium::runtime
