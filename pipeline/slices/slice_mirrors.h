// One projected slice per mirror orbit of the view grid.
//
// The reflections x -> -x and y -> -y fix the normal, so they leave every lobe of LobeModel
// unchanged (each is isotropic about the normal): rho(M wo, M wi) = rho(wo, wi). They map the
// octahedral hemisphere grid of view_grid.h onto itself, node to node, and the geodesic tree onto
// itself, leaf to leaf (format/basis/tree_mirror.h). So the slice at a mirrored view is the slice
// at the view with its leaves permuted, and the bake projects one slice of each orbit, about a
// quarter of the grid, instead of every slice.
#pragma once

#include <cstdint>
#include <vector>

namespace trillium::pipeline {

// A slice of an n x n grid (index j * n + i, as slice_view(i, j, n) and slice_weights number
// them) and the reflections that take its view to its orbit's first slice's view.
struct MirroredSlice {
  uint32_t slice = 0;
  bool mirror_x = false;  // the view's x negated: (i, j) -> (n - 1 - j, n - 1 - i)
  bool mirror_y = false;  // the view's y negated: (i, j) -> (j, i)
};

// The grid's orbits, in order of their first slice. Each is led by that slice (no reflection) and
// holds every other slice of the orbit once: 1, 2 or 4 slices. Together they hold every slice once.
std::vector<std::vector<MirroredSlice>> slice_orbits(uint32_t n);

// The leaf permutations of the two reflections at one level of the tree.
class LeafMirrors {
 public:
  explicit LeafMirrors(int level);
  // The means of slice s, given its orbit's first slice's means (one per leaf):
  // out[t] = first[M(t)], M the reflections of s.
  std::vector<double> reflect(const std::vector<double>& first, const MirroredSlice& s) const;

 private:
  std::vector<uint32_t> x_, y_;
};

}  // namespace trillium::pipeline
