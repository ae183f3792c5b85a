// The reference's uniforms (pipeline/reference/sampler.h): the Sobol points are the textbook
// ones, scrambling keeps them nets, every point is uniform, and pairs are independent.
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline/reference/sampler.h"

namespace trillium::reference {
namespace {

double fraction(uint32_t x) {
  return double(x) / 4294967296.0;
}

// The first eight points of Sobol's first two dimensions, in natural (not Gray-code) order.
TEST(Sobol, FirstPointsAreTheTextbookOnes) {
  const double d0[8] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  const double d1[8] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(fraction(sobol::dimension0(i)), d0[i]) << i;
    EXPECT_EQ(fraction(sobol::dimension1(i)), d1[i]) << i;
  }
}

// The byte tables of dimension 1 are its generator matrix (columns v_0 = 2^31,
// v_k = v_{k-1} ^ (v_{k-1} >> 1)) applied bit by bit, over all 32 bits; and the shortcut for a
// scrambled dimension 0 is the scramble of dimension 0.
TEST(Sobol, FastPathsAgreeWithTheDefinitions) {
  Pcg32 rng(1, 2);
  for (int t = 0; t < 100000; ++t) {
    const uint32_t index = rng.next_u32(), seed = rng.next_u32();
    uint32_t x = 0, v = 0x80000000u;
    for (uint32_t i = index; i != 0; i >>= 1, v ^= v >> 1)
      if (i & 1u) x ^= v;
    ASSERT_EQ(sobol::dimension1(index), x) << index;
    ASSERT_EQ(sobol::scrambled_dimension0(index, seed),
              sobol::owen_scramble(sobol::dimension0(index), seed));
  }
}

// Nested uniform scrambling: two values that share their top k bits still do after it, and
// it is a bijection (no two of many inputs collide).
TEST(Sobol, OwenScrambleKeepsDyadicIntervalsTogether) {
  Pcg32 rng(5, 6);
  std::set<uint32_t> outputs;
  for (int t = 0; t < 20000; ++t) {
    const uint32_t seed = rng.next_u32(), x = rng.next_u32();
    const int k = int(rng.next_u32() % 32);
    const uint32_t keep = k == 0 ? 0u : ~0u << (32 - k);
    const uint32_t y = (x & keep) | (rng.next_u32() & ~keep);
    const uint32_t sx = sobol::owen_scramble(x, seed), sy = sobol::owen_scramble(y, seed);
    EXPECT_EQ(sx & keep, sy & keep) << "k " << k;
    if (x != y && sx == sy) ADD_FAILURE() << "collision";
    outputs.insert(sobol::owen_scramble(uint32_t(t), 1234u));
  }
  EXPECT_EQ(outputs.size(), 20000u);
}

// Any power-of-two prefix of a pixel's pair is a (0, m, 2)-net: every elementary interval
// [a / 2^i, (a + 1) / 2^i) x [b / 2^j, (b + 1) / 2^j) with i + j = m holds exactly one point.
TEST(PixelSampler, PrefixesAreNetsInEveryPair) {
  for (uint64_t pixel : {0ull, 17ull, 65535ull}) {
    PixelSampler sampler(SamplerKind::kOwenSobol, 3, pixel);
    for (int m = 0; m <= 10; ++m) {
      const uint32_t n = 1u << m;
      std::vector<ShadeSample> s;
      for (uint32_t k = 0; k < n; ++k) s.push_back(sampler.sample(k));
      for (int pair = 0; pair < 5; ++pair) {
        for (int i = 0; i <= m; ++i) {
          const int j = m - i;
          std::vector<int> count(n, 0);
          for (const ShadeSample& p : s) {
            const glm::dvec2 v = pair == 0   ? p.pixel
                                 : pair == 1 ? p.light
                                 : pair == 2 ? p.light_aux
                                 : pair == 3 ? p.brdf
                                             : p.lobe;
            const uint32_t a = uint32_t(v.x * double(1u << i)), b = uint32_t(v.y * double(1u << j));
            ++count[(a << j) | b];
          }
          for (uint32_t c = 0; c < n; ++c)
            ASSERT_EQ(count[c], 1) << "pixel " << pixel << " m " << m << " pair " << pair
                                   << " interval " << c << " (i " << i << ")";
        }
      }
    }
  }
}

// Each point, over the pixels' random scrambles, is uniform on the square: the mean of a
// 1-sample estimate of int x^2 y dx dy = 1/6 over 200000 pixels is within 4 standard errors,
// for a sample index inside a prefix (5) and a first one (0). Different pairs of one sample are
// uncorrelated.
TEST(PixelSampler, EachPointIsUniformAndPairsAreIndependent) {
  for (uint32_t index : {0u, 5u}) {
    const int n = 200000;
    double s = 0.0, s2 = 0.0, cross = 0.0;
    for (int p = 0; p < n; ++p) {
      PixelSampler sampler(SamplerKind::kOwenSobol, 11, uint64_t(p));
      const ShadeSample u = sampler.sample(index);
      const double f = u.light.x * u.light.x * u.light.y;
      s += f;
      s2 += f * f;
      cross += (u.light.x - 0.5) * (u.brdf.x - 0.5);
    }
    const double mean = s / n, se = std::sqrt((s2 / n - mean * mean) / n);
    EXPECT_NEAR(mean, 1.0 / 6.0, 4.0 * se) << "index " << index;
    // Correlation of two independent uniforms: standard error 1 / sqrt(n) (times 1/12).
    EXPECT_NEAR(cross / n / (1.0 / 12.0), 0.0, 4.0 / std::sqrt(double(n))) << "index " << index;
  }
}

// A pure function of (seed, pixel, index): asking again, or in another order, gives the same.
TEST(PixelSampler, DeterministicAndSeedDependent) {
  PixelSampler a(SamplerKind::kOwenSobol, 7, 99), b(SamplerKind::kOwenSobol, 7, 99),
      c(SamplerKind::kOwenSobol, 8, 99);
  const ShadeSample a5 = a.sample(5);
  b.sample(9);
  const ShadeSample b5 = b.sample(5);
  EXPECT_EQ(a5.brdf.x, b5.brdf.x);
  EXPECT_EQ(a5.light.y, b5.light.y);
  EXPECT_NE(a5.brdf.x, c.sample(5).brdf.x);
}

// kIndependent keeps the pixel strata of the sample count it is told.
TEST(PixelSampler, IndependentStratifiesThePixel) {
  PixelSampler s(SamplerKind::kIndependent, 1, 2, 12);  // 3 x 4 strata
  for (uint32_t k = 0; k < 12; ++k) {
    const glm::dvec2 p = s.sample(k).pixel;
    EXPECT_EQ(int(p.x * 4), int(k % 4)) << k;
    EXPECT_EQ(int(p.y * 3), int(k / 4)) << k;
  }
}

TEST(PixelSampler, StratificationUsesTheMostSquareFactorPair) {
  int r, c;
  stratification(64, &r, &c);
  EXPECT_EQ(r * 100 + c, 8 * 100 + 8);
  stratification(12, &r, &c);
  EXPECT_EQ(r * 100 + c, 3 * 100 + 4);
  stratification(7, &r, &c);
  EXPECT_EQ(r * 100 + c, 1 * 100 + 7);
  stratification(1, &r, &c);
  EXPECT_EQ(r * 100 + c, 1 * 100 + 1);
}

TEST(PixelSampler, NamesRoundTrip) {
  for (SamplerKind k : {SamplerKind::kOwenSobol, SamplerKind::kIndependent})
    EXPECT_EQ(parse_sampler(sampler_name(k)), k);
  EXPECT_THROW(parse_sampler("halton"), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::reference
