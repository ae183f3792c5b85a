// Orthonormality, transforms, projection and truncation of the spherical Haar basis.
#include "format/basis/haar_basis.h"

#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/basis/projection.h"
#include "format/basis/sparse_wavelets.h"

namespace trillium::basis {
namespace {

// Basis function ids: 0..19 the root scaling functions, 20 + 3 w + l the wavelets. For a leaf,
// the non-zero functions and their values there, read off the tables (no transform involved).
void leaf_support(const HaarBasis& b, uint32_t leaf,
                  std::vector<std::pair<uint32_t, double>>& out) {
  out.clear();
  const TreeShape leaf_shape = b.tree().shape();
  const NodePath p = decode_node(leaf_shape, b.tree().leaf_node(leaf));
  const uint32_t root_node = leaf_shape.root_id(p.root);
  out.push_back({static_cast<uint32_t>(p.root), 1.0 / std::sqrt(b.tree().area(root_node))});
  uint32_t node = root_node;
  for (int d = 0; d < p.depth; ++d) {
    const uint32_t w = b.wavelet_of_tree_node(node);
    const int i = p.digits[d];
    for (int l = 0; l < 3; ++l) out.push_back({20u + 3u * w + l, b.node(w).psi[i][l]});
    node = b.tree().child(node, i);
  }
}

// Gram matrix sum_t a_t phi_i(t) phi_j(t) over the pairs sharing a leaf: every other pair has
// disjoint supports, so its product is exactly zero.
void check_gram(const HaarBasis& b, const std::vector<bool>* subset) {
  std::unordered_map<uint64_t, double> gram;
  std::vector<std::pair<uint32_t, double>> sup;
  for (uint32_t leaf = 0; leaf < b.tree().leaf_count(); ++leaf) {
    leaf_support(b, leaf, sup);
    const double a = b.tree().leaf_areas()[leaf];
    for (const auto& [i, vi] : sup) {
      if (subset && !(*subset)[i]) continue;
      for (const auto& [j, vj] : sup) {
        if (subset && !(*subset)[j]) continue;
        gram[(uint64_t{i} << 32) | j] += a * vi * vj;
      }
    }
  }
  double worst_diag = 0, worst_off = 0;
  size_t diag = 0;
  for (const auto& [key, v] : gram) {
    if ((key >> 32) == (key & 0xffffffffu)) {
      worst_diag = std::max(worst_diag, std::fabs(v - 1.0));
      ++diag;
    } else {
      worst_off = std::max(worst_off, std::fabs(v));
    }
  }
  size_t expected = b.size();
  if (subset) expected = static_cast<size_t>(std::count(subset->begin(), subset->end(), true));
  EXPECT_EQ(diag, expected);
  EXPECT_LT(worst_diag, 1e-12) << "level " << b.level();
  EXPECT_LT(worst_off, 1e-12) << "level " << b.level();
}

TEST(HaarBasis, GramMatrixIsIdentityUpToLevel4) {
  for (int L = 0; L <= 4; ++L) check_gram(HaarBasis::at_level(L), nullptr);
}

TEST(HaarBasis, GramMatrixOfRandomSubsetsAtLevels5And6) {
  std::mt19937_64 rng(3);
  for (int L : {5, 6}) {
    const HaarBasis& b = HaarBasis::at_level(L);
    std::vector<bool> subset(b.size());
    std::bernoulli_distribution pick(L == 5 ? 0.2 : 0.05);
    for (size_t i = 0; i < subset.size(); ++i) subset[i] = i < 20 || pick(rng);
    check_gram(b, &subset);
  }
}

TEST(HaarBasis, HouseholderMatrixIsOrthogonalWithAreaFirstColumn) {
  const HaarNode h = make_haar_node({0.1, 0.12, 0.09, 0.2});
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += h.w[k][i] * h.w[k][j];
      EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-15);
    }
  }
  EXPECT_NEAR(h.w[3][0], std::sqrt(0.2 / 0.51), 1e-16);
}

std::vector<double> random_vector(size_t n, uint64_t seed, double lo_exp = 0, double hi_exp = 0) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> e(lo_exp, hi_exp);
  std::vector<double> v(n);
  for (double& x : v) x = g(rng) * std::pow(10.0, e(rng));
  return v;
}

TEST(HaarBasis, InverseOfForwardIsIdentityAndParsevalHolds) {
  for (int L = 0; L <= 7; ++L) {
    const HaarBasis& b = HaarBasis::at_level(L);
    const std::vector<double> x = random_vector(b.size(), 100 + L);
    std::vector<double> c(b.size()), y(b.size());
    b.forward(x, c);
    b.inverse(c, y);
    double err = 0, ex = 0, ec = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      err = std::max(err, std::fabs(x[i] - y[i]));
      ex += x[i] * x[i];
      ec += c[i] * c[i];
    }
    EXPECT_LT(err, 1e-12) << "level " << L;
    EXPECT_NEAR(ec / ex, 1.0, 1e-13) << "level " << L;
  }
}

TEST(HaarBasis, FloatTransformsAgreeWithDouble) {
  const HaarBasis& b = HaarBasis::at_level(5);
  const std::vector<double> x = random_vector(b.size(), 9);
  std::vector<float> xf(x.begin(), x.end()), cf(b.size()), yf(b.size());
  std::vector<double> c(b.size());
  b.forward(x, c);
  b.forward(xf, cf);
  b.inverse(cf, yf);
  for (size_t i = 0; i < x.size(); ++i) {
    ASSERT_NEAR(cf[i], c[i], 2e-5 * (1 + std::fabs(c[i])));
    ASSERT_NEAR(yf[i], x[i], 4e-6 * (1 + std::fabs(x[i])));
  }
}

TEST(Projection, ConstantProjectsOntoTheRootsOnly) {
  for (int L : {0, 1, 3, 5, 7}) {
    const HaarBasis& b = HaarBasis::at_level(L);
    const auto means = project_leaf_means(
        b.tree(), [](const glm::dvec3&) { return 2.5; }, 2);
    const std::vector<double> c = b.analyse_means(means);
    for (int r = 0; r < 20; ++r) {
      EXPECT_NEAR(c[r], 2.5 * std::sqrt(b.tree().area(b.tree().shape().root_id(r))), 1e-12);
    }
    double worst = 0;
    for (size_t i = 20; i < c.size(); ++i) worst = std::max(worst, std::fabs(c[i]));
    EXPECT_LT(worst, 1e-12) << "level " << L;
  }
}

TEST(Projection, QuadratureIntegratesALinearFunctionOverEachTriangle) {
  // The integral of z over the sphere is zero and over the upper hemisphere is pi; the
  // quadrature's mean of z over any leaf times its area must add up to those.
  const GeodesicTree& t = GeodesicTree::at_level(3);
  for (int m : {4, 16}) {
    const auto means = project_leaf_means(
        t, [](const glm::dvec3& d) { return d.y; }, m);
    double total = 0, upper = 0;
    for (uint32_t i = 0; i < t.leaf_count(); ++i) {
      total += means[i] * t.leaf_areas()[i];
      upper += std::fabs(means[i]) * t.leaf_areas()[i];
    }
    EXPECT_NEAR(total, 0.0, 1e-12);
    // |y| integrates to 2 pi; leaves that straddle the equator make the sum of |mean| smaller.
    EXPECT_NEAR(upper, 2 * std::numbers::pi, 0.05);
  }
}

TEST(Projection, CoarseningMatchesProjectionAtTheCoarseLevel) {
  auto f = [](const glm::dvec3& d) { return std::exp(3 * d.x) + d.z * d.z; };
  const auto fine = project_leaf_means(GeodesicTree::at_level(5), f, 8);
  const auto coarse = coarsen_leaf_means(fine, 5, 2);
  const auto direct = project_leaf_means(GeodesicTree::at_level(2), f, 64);
  for (size_t i = 0; i < coarse.size(); ++i) EXPECT_NEAR(coarse[i], direct[i], 2e-5 * direct[i]);
}

TEST(Truncation, TopKErrorEqualsDroppedEnergy) {
  const HaarBasis& b = HaarBasis::at_level(5);
  const std::vector<double> x = random_vector(b.size(), 21, -8, 8);
  std::vector<double> c(b.size());
  b.forward(x, c);
  for (size_t k : {size_t{0}, size_t{1}, size_t{32}, size_t{1000}, size_t{b.wavelet_count()}}) {
    Truncation tr;
    const SparseWavelets s = keep_largest(b, c, k, &tr);
    EXPECT_EQ(s.size(), std::min<size_t>(k, b.wavelet_count()));
    EXPECT_TRUE(std::is_sorted(s.nodes.begin(), s.nodes.end()));
    const std::vector<double> d = densify(b, s);
    double dropped = 0;
    for (size_t i = 0; i < c.size(); ++i) dropped += (c[i] - d[i]) * (c[i] - d[i]);
    EXPECT_NEAR(tr.dropped_energy, dropped, 1e-12 * tr.total_energy);
    // The error in function space equals the coefficient-space error (orthonormality).
    std::vector<double> y(b.size());
    b.inverse(d, y);
    double fe = 0;
    for (size_t i = 0; i < x.size(); ++i) fe += (x[i] - y[i]) * (x[i] - y[i]);
    EXPECT_NEAR(fe, dropped, 1e-10 * tr.total_energy);
    for (int r = 0; r < 20; ++r) EXPECT_EQ(s.roots[r], c[r]);  // roots are always kept
  }
}

TEST(Truncation, ErrorTargetKeepsTheFewestNodes) {
  const HaarBasis& b = HaarBasis::at_level(4);
  const std::vector<double> x = random_vector(b.size(), 5);
  std::vector<double> c(b.size());
  b.forward(x, c);
  for (double eps : {0.0, 0.01, 0.1, 0.5, 1.0}) {
    Truncation tr;
    const SparseWavelets s = keep_to_error(b, c, eps, &tr);
    EXPECT_LE(tr.relative_error(), eps + 1e-15);
    if (s.size() > 0) {  // one node fewer would break the target
      Truncation fewer;
      keep_largest(b, c, s.size() - 1, &fewer);
      EXPECT_GT(fewer.relative_error(), eps);
    }
  }
}

}  // namespace
}  // namespace trillium::basis
