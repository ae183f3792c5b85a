#include "pipeline/slices/slice_mirrors.h"

#include <array>

#include "format/basis/geodesic_tree.h"
#include "format/basis/tree_mirror.h"

namespace trillium::pipeline {

std::vector<std::vector<MirroredSlice>> slice_orbits(uint32_t n) {
  std::vector<std::vector<MirroredSlice>> orbits;
  std::vector<char> placed(size_t(n) * n, 0);
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      if (placed[j * n + i]) continue;
      // The reflections are involutions and commute, so the slice each one takes (i, j) to is
      // taken back by the same one.
      const std::array<MirroredSlice, 4> images = {{
          {j * n + i, false, false},
          {(n - 1 - i) * n + (n - 1 - j), true, false},
          {i * n + j, false, true},
          {(n - 1 - j) * n + (n - 1 - i), true, true},
      }};
      std::vector<MirroredSlice> orbit;
      for (const MirroredSlice& s : images) {
        if (placed[s.slice]) continue;
        placed[s.slice] = 1;
        orbit.push_back(s);
      }
      orbits.push_back(std::move(orbit));
    }
  }
  return orbits;
}

LeafMirrors::LeafMirrors(int level)
    : x_(basis::mirrored_leaves(basis::GeodesicTree::at_level(level), 0)),
      y_(basis::mirrored_leaves(basis::GeodesicTree::at_level(level), 1)) {}

std::vector<double> LeafMirrors::reflect(const std::vector<double>& first,
                                         const MirroredSlice& s) const {
  std::vector<double> out(first.size());
  for (size_t t = 0; t < out.size(); ++t) {
    uint32_t m = uint32_t(t);
    if (s.mirror_x) m = x_[m];
    if (s.mirror_y) m = y_[m];
    out[t] = first[m];
  }
  return out;
}

}  // namespace trillium::pipeline
