// Every triple-product form against brute force over the leaves.
//
// Tolerance: |B - B_brute| <= 1e-10 * S, S = sum_t a_t |f_t g_t h_t| (the integral of |fgh|, the
// scale below which double rounding cannot resolve a signed sum). For non-negative functions S is
// the integral itself, so this is a plain relative error.
#include "tests/support/triple_product.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/vec3.hpp>

namespace trillium::runtime {
namespace {

using basis::HaarBasis;
using basis::SparseWavelets;

struct Inputs {
  SparseWavelets f, g, h;
};

// A random sparse function: each node present with probability p; magnitudes 10^[lo, hi].
SparseWavelets random_sparse(const HaarBasis& b, std::mt19937_64& rng, double p, double lo,
                             double hi) {
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> e(lo, hi);
  std::bernoulli_distribution keep(p);
  SparseWavelets s;
  for (double& r : s.roots) r = n(rng) * std::pow(10.0, e(rng));
  for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
    if (!keep(rng)) continue;
    s.nodes.push_back(w);
    s.details.push_back({n(rng) * std::pow(10.0, e(rng)), n(rng) * std::pow(10.0, e(rng)),
                         n(rng) * std::pow(10.0, e(rng))});
  }
  return s;
}

std::vector<double> leaf_means(const HaarBasis& b, const SparseWavelets& s) {
  return b.synthesise_means(basis::densify(b, s));
}

void check_all_forms(const HaarBasis& b, const Inputs& in, const char* what) {
  const auto fm = leaf_means(b, in.f), gm = leaf_means(b, in.g), hm = leaf_means(b, in.h);
  const double brute = triple_brute_force<double, double>(b.tree(), fm, gm, hm);
  double scale = 0;
  for (uint32_t t = 0; t < b.tree().leaf_count(); ++t) {
    scale += b.tree().leaf_areas()[t] * std::fabs(fm[t] * gm[t] * hm[t]);
  }
  const double tol = 1e-10 * scale + 1e-300;
  SCOPED_TRACE(testing::Message() << what << ", level " << b.level() << ", B " << brute);

  EXPECT_NEAR((triple_sparse<double, double>(b, in.f, in.g, in.h)), brute, tol) << "sparse";
  const std::vector<double> fd = basis::densify(b, in.f);
  EXPECT_NEAR((triple_sparse_dense_light<double, double>(b, fd, in.g, in.h)), brute, tol)
      << "dense light";
  const std::vector<double> pyramid = b.mean_pyramid(fm);
  const double lookup = triple_sparse_lookup<double, double>(
      b, [&](uint32_t node) { return pyramid[node]; }, in.g, in.h);
  EXPECT_NEAR(lookup, brute, tol) << "lookup";
  // Dense scaling at the finest level: scaling coefficients c = sqrt(a) * mean.
  std::vector<double> inv_sqrt(b.size()), fc(b.size()), gc(b.size()), hc(b.size());
  for (uint32_t t = 0; t < b.size(); ++t) inv_sqrt[t] = 1.0 / std::sqrt(b.tree().leaf_areas()[t]);
  b.scaling_from_means(fm, fc);
  b.scaling_from_means(gm, gc);
  b.scaling_from_means(hm, hc);
  EXPECT_NEAR((triple_dense_scaling<double, double>(inv_sqrt, fc, gc, hc)), brute, tol)
      << "dense scaling";
}

TEST(TripleProduct, RandomSparseInputsAtLevels0To6) {
  std::mt19937_64 rng(42);
  for (int L = 0; L <= 6; ++L) {
    const HaarBasis& b = HaarBasis::at_level(L);
    for (double p : {0.02, 0.3, 1.0}) {
      Inputs in{random_sparse(b, rng, p, 0, 0), random_sparse(b, rng, p, 0, 0),
                random_sparse(b, rng, p, 0, 0)};
      check_all_forms(b, in, "random");
    }
  }
}

TEST(TripleProduct, MagnitudesFrom1eMinus8To1e8InTheSameFunction) {
  std::mt19937_64 rng(7);
  for (int L : {1, 3, 5}) {
    const HaarBasis& b = HaarBasis::at_level(L);
    Inputs in{random_sparse(b, rng, 0.2, -8, 8), random_sparse(b, rng, 0.2, -8, 8),
              random_sparse(b, rng, 0.2, -8, 8)};
    check_all_forms(b, in, "wide magnitudes");
  }
}

TEST(TripleProduct, OneHotAndZeroInputs) {
  std::mt19937_64 rng(3);
  for (int L : {0, 2, 4}) {
    const HaarBasis& b = HaarBasis::at_level(L);
    SparseWavelets zero;
    Inputs z{zero, random_sparse(b, rng, 0.5, 0, 0), random_sparse(b, rng, 0.5, 0, 0)};
    check_all_forms(b, z, "zero light");
    Inputs zz{zero, zero, zero};
    check_all_forms(b, zz, "all zero");
    EXPECT_EQ((triple_sparse<double, double>(b, zero, zero, zero)), 0.0);
    // One-hot: a single root or a single wavelet coefficient in each function.
    for (int trial = 0; trial < 20 && b.wavelet_count() > 0; ++trial) {
      std::uniform_int_distribution<uint32_t> pick(0, b.wavelet_count() - 1);
      std::uniform_int_distribution<int> l3(0, 2), root(0, 19);
      auto one_hot = [&](bool wavelet) {
        SparseWavelets s;
        if (wavelet) {
          s.nodes = {pick(rng)};
          s.details = {{0, 0, 0}};
          s.details[0][l3(rng)] = 1.0;
        } else {
          s.roots[root(rng)] = 1.0;
        }
        return s;
      };
      Inputs in{one_hot(trial % 2 == 0), one_hot(trial % 3 == 0), one_hot(true)};
      check_all_forms(b, in, "one hot");
    }
  }
}

// A non-negative, visibility-like product: the plain relative error is then the statement.
TEST(TripleProduct, NonNegativeFunctionsPlainRelativeError) {
  const HaarBasis& b = HaarBasis::at_level(5);
  std::vector<double> L(b.size()), V(b.size()), R(b.size());
  for (uint32_t t = 0; t < b.size(); ++t) {
    const glm::dvec3 d = b.tree().centre(b.tree().leaf_node(t));
    L[t] = 1.0 + 50.0 * std::pow(std::max(0.0, d.x), 200.0);  // sky + sun
    V[t] = (d.z > 0 && !(d.x > 0.3 && d.y > 0.1)) ? 1.0 : 0.0;
    R[t] = std::max(0.0, d.z) / 3.14159265358979;
  }
  const double brute = triple_brute_force<double, double>(b.tree(), L, V, R);
  const auto sl = basis::sparsify(b, b.analyse_means(L));
  const auto sv = basis::sparsify(b, b.analyse_means(V));
  const auto sr = basis::sparsify(b, b.analyse_means(R));
  EXPECT_NEAR((triple_sparse<double, double>(b, sl, sv, sr) / brute), 1.0, 1e-10);
}

TEST(TripleProduct, RgbLightingEqualsThreeScalarProducts) {
  std::mt19937_64 rng(9);
  const HaarBasis& b = HaarBasis::at_level(4);
  const SparseWavelets r = random_sparse(b, rng, 0.3, 0, 0), gch = random_sparse(b, rng, 0.3, 0, 0),
                       bl = random_sparse(b, rng, 0.3, 0, 0);
  const SparseWavelets v = random_sparse(b, rng, 0.3, 0, 0), rho = random_sparse(b, rng, 0.3, 0, 0);
  const auto dr = basis::densify(b, r), dg = basis::densify(b, gch), db = basis::densify(b, bl);
  std::vector<glm::dvec3> rgb(b.size());
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = {dr[i], dg[i], db[i]};
  const glm::dvec3 got = triple_sparse_dense_light<glm::dvec3, double>(b, rgb, v, rho);
  const double sx = triple_sparse_dense_light<double, double>(b, dr, v, rho);
  EXPECT_NEAR(got.x, sx, 1e-12);
  const double sy = triple_sparse_dense_light<double, double>(b, dg, v, rho);
  EXPECT_NEAR(got.y, sy, 1e-12);
  const double sz = triple_sparse_dense_light<double, double>(b, db, v, rho);
  EXPECT_NEAR(got.z, sz, 1e-12);
}

TEST(TripleProduct, FloatFormsTrackDouble) {
  std::mt19937_64 rng(13);
  const HaarBasis& b = HaarBasis::at_level(5);
  const SparseWavelets f = random_sparse(b, rng, 0.05, 0, 0), g = random_sparse(b, rng, 0.05, 0, 0),
                       h = random_sparse(b, rng, 0.05, 0, 0);
  const double ref = triple_sparse<double, double>(b, f, g, h);
  const auto ff = basis::convert<float>(f), gf = basis::convert<float>(g),
             hf = basis::convert<float>(h);
  const float got = triple_sparse<float, float>(b, ff, gf, hf);
  double scale = 0;
  const auto fm = leaf_means(b, f), gm = leaf_means(b, g), hm = leaf_means(b, h);
  for (uint32_t t = 0; t < b.size(); ++t)
    scale += b.tree().leaf_areas()[t] * std::fabs(fm[t] * gm[t] * hm[t]);
  EXPECT_NEAR(got, ref, 1e-5 * scale);
}

}  // namespace
}  // namespace trillium::runtime
