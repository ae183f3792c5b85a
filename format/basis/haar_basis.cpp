#include "format/basis/haar_basis.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace trillium::basis {

HaarNode make_haar_node(const std::array<double, 4>& a) {
  HaarNode h{};
  const double total = a[0] + a[1] + a[2] + a[3];
  double w0[4], v[4];
  for (int i = 0; i < 4; ++i) w0[i] = std::sqrt(a[i] / total);
  for (int i = 0; i < 4; ++i) v[i] = w0[i] - (i == 0 ? 1.0 : 0.0);
  // v.v = 2 (1 - w0_0) exactly in real arithmetic; use it rather than summing squares.
  const double vv = 2.0 * (1.0 - w0[0]);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) h.w[i][j] = (i == j ? 1.0 : 0.0) - 2.0 * v[i] * v[j] / vv;
  }
  for (int i = 0; i < 4; ++i) h.w[i][0] = w0[i];      // exact first column
  for (int j = 0; j < 4; ++j) h.w[0][j] = h.w[j][0];  // and row (W is symmetric)
  for (int i = 0; i < 4; ++i) {
    h.child_area[i] = a[i];
    const double inv_sqrt = 1.0 / std::sqrt(a[i]);
    for (int l = 0; l < 3; ++l) h.psi[i][l] = h.w[i][l + 1] * inv_sqrt;
  }
  h.area = total;
  for (int l = 0; l < 3; ++l) {
    for (int m = 0; m < 3; ++m) {
      for (int n = 0; n < 3; ++n) {
        double s = 0.0;
        for (int i = 0; i < 4; ++i) {
          s += h.w[i][l + 1] * h.w[i][m + 1] * h.w[i][n + 1] / std::sqrt(a[i]);
        }
        h.t[l][m][n] = s;
      }
    }
  }
  return h;
}

HaarBasis::HaarBasis(int level) : tree_(GeodesicTree::at_level(level)) {
  const TreeShape shape = tree_.shape();
  wavelet_of_tree_node_.assign(shape.node_count(), kInvalidNode);
  tree_node_of_wavelet_.reserve(shape.internal_count());
  nodes_.reserve(shape.internal_count());
  wavelets_by_depth_.resize(static_cast<size_t>(level));
  // Tree nodes in pre-order; internal ones appear in wavelet-id order.
  for (uint32_t n = 0; n < shape.node_count(); ++n) {
    if (tree_.node_depth(n) == level) continue;
    wavelet_of_tree_node_[n] = static_cast<uint32_t>(nodes_.size());
    wavelets_by_depth_[tree_.node_depth(n)].push_back(static_cast<uint32_t>(nodes_.size()));
    tree_node_of_wavelet_.push_back(n);
    std::array<double, 4> a{};
    for (int c = 0; c < 4; ++c) a[c] = tree_.area(tree_.child(n, c));
    nodes_.push_back(make_haar_node(a));
  }
}

const HaarBasis& HaarBasis::at_level(int level) {
  static std::mutex mutex;
  static std::unique_ptr<HaarBasis> cache[kMaxLevel + 1];
  if (level < 0 || level > kMaxLevel) {
    throw std::invalid_argument("basis level " + std::to_string(level) + " outside 0.." +
                                std::to_string(kMaxLevel));
  }
  const GeodesicTree& tree = GeodesicTree::at_level(level);  // outside our lock
  (void)tree;
  std::lock_guard lock(mutex);
  if (!cache[level]) cache[level] = std::make_unique<HaarBasis>(level);
  return *cache[level];
}

std::span<const HaarNodeF> HaarBasis::nodes_f() const {
  static std::mutex mutex;
  std::lock_guard lock(mutex);
  if (!nodes_f_ready_) {
    nodes_f_.resize(nodes_.size());
    for (size_t k = 0; k < nodes_.size(); ++k) {
      const HaarNode& d = nodes_[k];
      HaarNodeF& f = nodes_f_[k];
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) f.w[i][j] = static_cast<float>(d.w[i][j]);
        for (int l = 0; l < 3; ++l) f.psi[i][l] = static_cast<float>(d.psi[i][l]);
        f.child_area[i] = static_cast<float>(d.child_area[i]);
      }
      for (int l = 0; l < 3; ++l)
        for (int m = 0; m < 3; ++m)
          for (int n = 0; n < 3; ++n) f.t[l][m][n] = static_cast<float>(d.t[l][m][n]);
      f.area = static_cast<float>(d.area);
    }
    nodes_f_ready_ = true;
  }
  return nodes_f_;
}

void HaarBasis::scaling_from_means(std::span<const double> means, std::span<double> scaling) const {
  const auto areas = tree_.leaf_areas();
  for (size_t i = 0; i < areas.size(); ++i) scaling[i] = std::sqrt(areas[i]) * means[i];
}

void HaarBasis::means_from_scaling(std::span<const double> scaling, std::span<double> means) const {
  const auto areas = tree_.leaf_areas();
  for (size_t i = 0; i < areas.size(); ++i) means[i] = scaling[i] / std::sqrt(areas[i]);
}

// Bottom-up over a per-depth scratch: the leaves under a depth-d node are a contiguous run of
// 4^(L-d) leaf indices, so a level-by-level sweep over leaf-ordered arrays needs no tree walk.
// Scaling coefficients of depth-d nodes are kept in leaf order of their first leaf.
template <class Real>
void HaarBasis::forward_impl(std::span<const HaarNodeT<Real>> nodes, std::span<const Real> in,
                             std::span<Real> out) const {
  const int L = level();
  const uint32_t leaves = tree_.leaf_count();
  if (in.size() != leaves || out.size() != leaves) {
    throw std::invalid_argument("forward transform: expected " + std::to_string(leaves) +
                                " coefficients");
  }
  std::vector<Real> c(in.begin(), in.end());  // current-depth scaling, compacted
  for (int d = L - 1; d >= 0; --d) {
    const std::vector<uint32_t>& order = wavelets_by_depth_[d];
    const uint32_t count = static_cast<uint32_t>(order.size());
    for (uint32_t k = 0; k < count; ++k) {
      const uint32_t w = order[k];
      const HaarNodeT<Real>& h = nodes[w];
      const Real c0 = c[4 * k], c1 = c[4 * k + 1], c2 = c[4 * k + 2], c3 = c[4 * k + 3];
      Real r[4];
      for (int j = 0; j < 4; ++j)
        r[j] = h.w[0][j] * c0 + h.w[1][j] * c1 + h.w[2][j] * c2 + h.w[3][j] * c3;
      c[k] = r[0];
      out[kRootCount + 3 * w + 0] = r[1];
      out[kRootCount + 3 * w + 1] = r[2];
      out[kRootCount + 3 * w + 2] = r[3];
    }
  }
  for (int r = 0; r < kRootCount; ++r) out[r] = c[r];
}

template <class Real>
void HaarBasis::inverse_impl(std::span<const HaarNodeT<Real>> nodes, std::span<const Real> in,
                             std::span<Real> out) const {
  const int L = level();
  const uint32_t leaves = tree_.leaf_count();
  if (in.size() != leaves || out.size() != leaves) {
    throw std::invalid_argument("inverse transform: expected " + std::to_string(leaves) +
                                " coefficients");
  }
  std::vector<Real> c(leaves), next(leaves);
  for (int r = 0; r < kRootCount; ++r) c[r] = in[r];
  for (int d = 0; d < L; ++d) {
    const std::vector<uint32_t>& order = wavelets_by_depth_[d];
    const uint32_t count = static_cast<uint32_t>(order.size());
    for (uint32_t k = 0; k < count; ++k) {
      const uint32_t w = order[k];
      const HaarNodeT<Real>& h = nodes[w];
      const Real s[4] = {c[k], in[kRootCount + 3 * w], in[kRootCount + 3 * w + 1],
                         in[kRootCount + 3 * w + 2]};
      for (int i = 0; i < 4; ++i) {
        next[4 * k + i] = h.w[i][0] * s[0] + h.w[i][1] * s[1] + h.w[i][2] * s[2] + h.w[i][3] * s[3];
      }
    }
    std::swap(c, next);
  }
  std::copy(c.begin(), c.end(), out.begin());
}

void HaarBasis::forward(std::span<const double> in, std::span<double> out) const {
  forward_impl<double>(nodes_, in, out);
}
void HaarBasis::inverse(std::span<const double> in, std::span<double> out) const {
  inverse_impl<double>(nodes_, in, out);
}
void HaarBasis::forward(std::span<const float> in, std::span<float> out) const {
  forward_impl<float>(nodes_f(), in, out);
}
void HaarBasis::inverse(std::span<const float> in, std::span<float> out) const {
  inverse_impl<float>(nodes_f(), in, out);
}

std::vector<double> HaarBasis::analyse_means(std::span<const double> means) const {
  std::vector<double> s(size()), out(size());
  scaling_from_means(means, s);
  forward(s, out);
  return out;
}

std::vector<double> HaarBasis::synthesise_means(std::span<const double> coeffs) const {
  std::vector<double> s(size()), out(size());
  inverse(coeffs, s);
  means_from_scaling(s, out);
  return out;
}

std::vector<double> HaarBasis::mean_pyramid(std::span<const double> leaf_means) const {
  const TreeShape shape = tree_.shape();
  std::vector<double> integral(shape.node_count(), 0.0);
  for (uint32_t i = 0; i < tree_.leaf_count(); ++i) {
    integral[tree_.leaf_node(i)] = leaf_means[i] * tree_.leaf_areas()[i];
  }
  for (uint32_t n = shape.node_count(); n-- > 0;) {  // children have larger ids
    if (tree_.node_depth(n) == level()) continue;
    double s = 0.0;
    for (int c = 0; c < 4; ++c) s += integral[tree_.child(n, c)];
    integral[n] = s;
  }
  std::vector<double> mean(shape.node_count());
  for (uint32_t n = 0; n < shape.node_count(); ++n) mean[n] = integral[n] / tree_.area(n);
  return mean;
}

}  // namespace trillium::basis
