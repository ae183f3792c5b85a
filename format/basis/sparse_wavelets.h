// The sparse representation shared by every later stage, and non-linear approximation.
//
// Layout of a sparse function at level L:
//   roots[20]              scaling coefficients of the roots (always kept)
//   nodes[k]               wavelet ids (tree_shape.h), strictly increasing: depth-first order,
//                          so a subtree is a contiguous run of the list
//   details[k][3]          the node's three wavelet coefficients (l = 1, 2, 3)
// A node is kept or dropped as a whole: the budget k counts nodes (3 coefficients each), and
// "coefficients" in reports means 20 + 3 k.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "format/basis/haar_basis.h"

namespace trillium::basis {

template <class Real>
struct SparseWaveletsT {
  std::array<Real, kRootCount> roots{};
  std::vector<uint32_t> nodes;
  std::vector<std::array<Real, 3>> details;

  size_t size() const { return nodes.size(); }
};
using SparseWavelets = SparseWaveletsT<double>;
using SparseWaveletsF = SparseWaveletsT<float>;

// What a truncation kept and dropped, as L2 energies (sums of squared coefficients, which by
// orthonormality are the squared L2 norms of the functions they stand for).
struct Truncation {
  size_t kept_nodes = 0;
  double total_energy = 0.0;
  double dropped_energy = 0.0;
  // Relative L2 error of the truncated function: sqrt(dropped / total) (0 for the zero function).
  double relative_error() const;
};

// All non-zero nodes of a dense coefficient vector.
SparseWavelets sparsify(const HaarBasis& basis, std::span<const double> dense);
// Dense coefficient vector from a sparse one.
std::vector<double> densify(const HaarBasis& basis, const SparseWavelets& sparse);

// Keeps the k nodes of largest energy d1^2 + d2^2 + d3^2 (ties: lower wavelet id first), which
// minimises the L2 error among node-granular selections of k nodes.
SparseWavelets keep_largest(const HaarBasis& basis, std::span<const double> dense, size_t k,
                            Truncation* report = nullptr);
// Keeps the fewest nodes whose dropped energy is at most eps^2 of the total (relative L2 error
// <= eps).
SparseWavelets keep_to_error(const HaarBasis& basis, std::span<const double> dense, double eps,
                             Truncation* report = nullptr);

template <class To, class From>
SparseWaveletsT<To> convert(const SparseWaveletsT<From>& s) {
  SparseWaveletsT<To> out;
  for (int r = 0; r < kRootCount; ++r) out.roots[r] = static_cast<To>(s.roots[r]);
  out.nodes = s.nodes;
  out.details.resize(s.details.size());
  for (size_t i = 0; i < s.details.size(); ++i) {
    for (int l = 0; l < 3; ++l) out.details[i][l] = static_cast<To>(s.details[i][l]);
  }
  return out;
}

}  // namespace trillium::basis
