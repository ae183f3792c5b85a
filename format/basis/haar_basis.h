// Orthonormal area-weighted spherical Haar wavelets on the geodesic tree ("householder-haar-v1").
//
// For an internal node with child areas a_0..a_3 (A = sum a_i), W is the Householder reflection
// I - 2 v v^T / (v^T v), v = w0 - e0, w0 = (sqrt(a_i / A))_i: symmetric, orthogonal, first column
// w0. With child scaling coefficients c_i = integral of f over child i / sqrt(a_i):
//   analysis   [c_parent, d_1, d_2, d_3] = W^T [c_0, c_1, c_2, c_3]
//   synthesis  [c_0 .. c_3]               = W   [c_parent, d_1, d_2, d_3]
// Wavelet l (1..3) is the function equal to W[i][l] / sqrt(a_i) on child i: orthonormal in
// L2(S^2) for any areas, with zero mean.
//
// Dense coefficient vector of a function at level L (size 20 * 4^L, the leaf count):
//   [0, 20)            scaling coefficients of the 20 roots, c = integral / sqrt(area)
//   20 + 3 w + (l - 1) wavelet l of internal node w (wavelet id, see tree_shape.h)
// Leaf arrays (means or scaling coefficients) are indexed by leaf index.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "format/basis/geodesic_tree.h"

namespace trillium::basis {

inline constexpr const char* kWaveletName = "householder-haar-v1";
inline constexpr const char* kNumberingName = "dfs-preorder-v1";

// Everything the transforms and the triple product need about one internal node.
template <class Real>
struct HaarNodeT {
  Real w[4][4];        // W[i][j]
  Real psi[4][3];      // value of wavelet l + 1 on child i: W[i][l + 1] / sqrt(a_i)
  Real t[3][3][3];     // T_lmn = sum_i W[i][l] W[i][m] W[i][n] / sqrt(a_i), l, m, n in 1..3
  Real child_area[4];  // a_i
  Real area;           // A
};
using HaarNode = HaarNodeT<double>;
using HaarNodeF = HaarNodeT<float>;

class HaarBasis {
 public:
  explicit HaarBasis(int level);
  // Shared, lazily built bases (thread-safe).
  static const HaarBasis& at_level(int level);

  int level() const { return tree_.depth(); }
  const GeodesicTree& tree() const { return tree_; }
  // Length of a dense coefficient vector (= leaf count = 20 * 4^L).
  uint32_t size() const { return tree_.leaf_count(); }
  uint32_t wavelet_count() const { return static_cast<uint32_t>(nodes_.size()); }

  const HaarNode& node(uint32_t w) const { return nodes_[w]; }
  std::span<const HaarNode> nodes() const { return nodes_; }
  // Float copies for the runtime, built on first use.
  std::span<const HaarNodeF> nodes_f() const;
  uint32_t tree_node_of_wavelet(uint32_t w) const { return tree_node_of_wavelet_[w]; }
  // Wavelet id of an internal tree node; kInvalidNode for a leaf.
  uint32_t wavelet_of_tree_node(uint32_t n) const { return wavelet_of_tree_node_[n]; }
  int wavelet_depth(uint32_t w) const { return tree_.node_depth(tree_node_of_wavelet_[w]); }
  // Shape of the wavelet-id numbering (the tree of depth L - 1).
  TreeShape wavelet_shape() const { return TreeShape{tree_.depth() > 0 ? tree_.depth() - 1 : 0}; }

  // Leaf means <-> leaf scaling coefficients (c = sqrt(a) * mean).
  void scaling_from_means(std::span<const double> means, std::span<double> scaling) const;
  void means_from_scaling(std::span<const double> scaling, std::span<double> means) const;

  // O(N) transforms between leaf scaling coefficients and the dense coefficient vector.
  void forward(std::span<const double> leaf_scaling, std::span<double> coeffs) const;
  void inverse(std::span<const double> coeffs, std::span<double> leaf_scaling) const;
  void forward(std::span<const float> leaf_scaling, std::span<float> coeffs) const;
  void inverse(std::span<const float> coeffs, std::span<float> leaf_scaling) const;

  // Convenience: dense coefficients of a function given by its leaf means.
  std::vector<double> analyse_means(std::span<const double> means) const;
  std::vector<double> synthesise_means(std::span<const double> coeffs) const;

  // Mean of the function on every tree node (index = node id), from its leaf means.
  std::vector<double> mean_pyramid(std::span<const double> leaf_means) const;

 private:
  template <class Real>
  void forward_impl(std::span<const HaarNodeT<Real>> nodes, std::span<const Real> in,
                    std::span<Real> out) const;
  template <class Real>
  void inverse_impl(std::span<const HaarNodeT<Real>> nodes, std::span<const Real> in,
                    std::span<Real> out) const;

  const GeodesicTree& tree_;
  std::vector<HaarNode> nodes_;
  mutable std::vector<HaarNodeF> nodes_f_;
  mutable bool nodes_f_ready_ = false;
  std::vector<uint32_t> tree_node_of_wavelet_;
  std::vector<uint32_t> wavelet_of_tree_node_;
  // Wavelet ids of the depth-d nodes, left to right: the transforms sweep these level by level.
  std::vector<std::vector<uint32_t>> wavelets_by_depth_;
};

// Builds the Householder matrix and derived tables of a node from its four child areas.
HaarNode make_haar_node(const std::array<double, 4>& child_area);

}  // namespace trillium::basis
