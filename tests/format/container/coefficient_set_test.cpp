// Coefficient sets: layout invariants, band bookkeeping against brute force, and the error of
// every encoding against its analytic bound.
#include "format/container/coefficient_set.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "format/basis/haar_basis.h"
#include "tests/format/container/synthetic_archive.h"

namespace trillium::format {
namespace {

using basis::SparseWaveletsF;

TEST(Bands, NodeCountsAndIdsMatchBruteForce) {
  for (int level = 1; level <= 5; ++level) {
    const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
    for (int begin = 0; begin < level; ++begin) {
      for (int end = begin + 1; end <= level; ++end) {
        std::vector<uint32_t> brute;
        for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
          const int d = b.wavelet_depth(w);
          ASSERT_EQ(wavelet_depth(level, w), d);
          if (d >= begin && d < end) brute.push_back(w);
        }
        EXPECT_EQ(band_wavelets(level, begin, end), brute) << level << " " << begin << " " << end;
        EXPECT_EQ(band_node_count(begin, end), brute.size());
      }
    }
  }
}

// Items with a wide dynamic range: realistic visibility plus scaled copies.
std::vector<SparseWaveletsF> items(int level) {
  const uint32_t side = 8;
  const std::vector<uint8_t> coverage = testing::synthetic_coverage(side, side);
  std::vector<SparseWaveletsF> v =
      testing::synthetic_visibility(level, side, side, coverage, 40, 16, 7);
  for (size_t i = 0; i < v.size(); i += 3) {
    const float k = std::pow(10.0f, static_cast<float>(i % 7) - 3.0f);
    for (float& r : v[i].roots) r *= k;
    for (auto& d : v[i].details) {
      for (float& x : d) x *= k;
    }
  }
  return v;
}

struct ErrorStats {
  double max = 0.0, rms = 0.0;
};

TEST(Encodings, ErrorsStayWithinTheirBounds) {
  const int level = 4;
  const std::vector<SparseWaveletsF> in = items(level);
  const std::vector<int> edges = {0, 2, 3, 4};
  std::printf("encoding  max |err| / item max   RMS err / item max   (%zu items)\n", in.size());
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    const CoefficientSet set = encode_set(level, in, e, edges, false);
    ASSERT_EQ(set.item_count, in.size());
    ASSERT_EQ(set.bands.size(), 3u);
    double sum = 0.0, worst = 0.0;
    size_t n = 0;
    for (uint32_t i = 0; i < set.item_count; ++i) {
      const SparseWaveletsF out = set.decode(i);
      ASSERT_EQ(out.nodes, in[i].nodes);
      double item_max = 0.0, root_max = 0.0, detail_max = 0.0;
      for (float r : in[i].roots) root_max = std::max(root_max, double{std::fabs(r)});
      for (const auto& d : in[i].details) {
        for (float x : d) detail_max = std::max(detail_max, double{std::fabs(x)});
      }
      item_max = std::max(root_max, detail_max);
      auto check = [&](double want, double got, double scale) {
        const double err = std::fabs(got - want);
        double bound = 0.0;
        switch (e) {
          case Encoding::kFloat32:
            bound = 0.0;
            break;  // the inputs are floats: exact
          case Encoding::kFloat16:
            bound = std::max(std::fabs(want) * std::ldexp(1.0, -11), std::ldexp(1.0, -25));
            break;
          case Encoding::kSnorm16:
            bound = scale * (0.5 / 32767 + 3 * std::ldexp(1.0, -24));
            break;
          case Encoding::kSnorm8:
            bound = scale * (0.5 / 127 + 3 * std::ldexp(1.0, -24));
            break;
        }
        ASSERT_LE(err, bound) << encoding_name(e) << " item " << i << " value " << want;
        const double rel = item_max > 0 ? err / item_max : 0.0;
        worst = std::max(worst, rel);
        sum += rel * rel;
        ++n;
      };
      for (int r = 0; r < basis::kRootCount; ++r) check(in[i].roots[r], out.roots[r], root_max);
      for (size_t k = 0; k < out.nodes.size(); ++k) {
        for (int l = 0; l < 3; ++l) check(in[i].details[k][l], out.details[k][l], detail_max);
      }
    }
    std::printf("%-8s  %.3e              %.3e\n", std::string(encoding_name(e)).c_str(), worst,
                std::sqrt(sum / n));
    if (e == Encoding::kSnorm16) {
      EXPECT_LE(worst, 0.5 / 32767 + 1e-7);
    }
    if (e == Encoding::kSnorm8) {
      EXPECT_LE(worst, 0.5 / 127 + 1e-7);
    }
  }
}

TEST(Encodings, NamesAndSizes) {
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    Encoding back;
    ASSERT_TRUE(parse_encoding(encoding_name(e), &back));
    EXPECT_EQ(back, e);
  }
  Encoding e;
  EXPECT_FALSE(parse_encoding("snorm32", &e));
  EXPECT_EQ(encoding_bytes(Encoding::kFloat32), 4u);
  EXPECT_EQ(encoding_bytes(Encoding::kSnorm8), 1u);
  // The snorm minimum decodes like its neighbour (GL's snorm rule).
  const int16_t lowest = INT16_MIN, next = INT16_MIN + 1;
  EXPECT_EQ(decode_code(Encoding::kSnorm16, reinterpret_cast<const uint8_t*>(&lowest), 2.0f),
            -2.0f);
  EXPECT_EQ(decode_code(Encoding::kSnorm16, reinterpret_cast<const uint8_t*>(&next), 2.0f), -2.0f);
}

TEST(CoefficientSet, SparseLayoutIsCoarseToFine) {
  const int level = 4;
  const std::vector<SparseWaveletsF> in = items(level);
  const std::vector<int> edges = {0, 1, 3, 4};
  const CoefficientSet set = encode_set(level, in, Encoding::kSnorm16, edges, false);
  size_t total = 0;
  for (size_t b = 0; b < set.bands.size(); ++b) {
    const CoefficientBand& band = set.bands[b];
    EXPECT_EQ(band.depth_begin, edges[b]);
    EXPECT_EQ(band.depth_end, edges[b + 1]);
    ASSERT_EQ(band.offsets.size(), set.item_count + 1);
    EXPECT_EQ(band.offsets.front(), 0u);
    EXPECT_EQ(band.entry_count(set.item_count, level), band.nodes.size());
    EXPECT_EQ(band.codes.size(), band.nodes.size() * 3 * 2);
    for (uint32_t i = 0; i < set.item_count; ++i) {
      for (uint32_t k = band.offsets[i]; k < band.offsets[i + 1]; ++k) {
        const int d = wavelet_depth(level, band.nodes[k]);
        EXPECT_GE(d, band.depth_begin);
        EXPECT_LT(d, band.depth_end);
        if (k > band.offsets[i]) {
          EXPECT_LT(band.nodes[k - 1], band.nodes[k]);
        }
      }
    }
    total += band.nodes.size();
  }
  size_t kept = 0;
  for (const auto& f : in) kept += f.size();
  EXPECT_EQ(total, kept);
  // A prefix of the bands holds exactly the coarse nodes.
  for (uint32_t i = 0; i < set.item_count; i += 5) {
    const SparseWaveletsF coarse = set.decode(i, 2);
    std::vector<uint32_t> want;
    for (uint32_t n : in[i].nodes) {
      if (wavelet_depth(level, n) < edges[2]) want.push_back(n);
    }
    EXPECT_EQ(coarse.nodes, want);
  }
}

TEST(CoefficientSet, DenseLayoutStoresEveryNode) {
  const int level = 3;
  const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
  std::vector<SparseWaveletsF> in(3);
  std::mt19937 rng(5);
  std::normal_distribution<float> g;
  for (auto& f : in) {
    for (float& r : f.roots) r = g(rng);
    for (uint32_t w = 0; w < b.wavelet_count(); w += 3) {  // a third of the nodes; the rest 0
      f.nodes.push_back(w);
      f.details.push_back({g(rng), g(rng), g(rng)});
    }
  }
  const std::vector<int> edges = {0, 2, 3};
  const CoefficientSet set = encode_set(level, in, Encoding::kFloat32, edges, true);
  for (const CoefficientBand& band : set.bands) {
    EXPECT_TRUE(band.offsets.empty());
    EXPECT_TRUE(band.nodes.empty());
    EXPECT_EQ(band.codes.size(),
              3 * 4 * in.size() * band_node_count(band.depth_begin, band.depth_end));
  }
  for (uint32_t i = 0; i < in.size(); ++i) {
    const SparseWaveletsF out = set.decode(i);
    ASSERT_EQ(out.nodes.size(), b.wavelet_count());
    for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
      EXPECT_EQ(out.nodes[w], w);
      for (int l = 0; l < 3; ++l) {
        EXPECT_EQ(out.details[w][l], w % 3 == 0 ? in[i].details[w / 3][l] : 0.0f);
      }
    }
  }
}

TEST(CoefficientSet, RefusesWhatItCannotStore) {
  SparseWaveletsF f;
  f.nodes = {5, 3};
  f.details = {{1, 1, 1}, {1, 1, 1}};
  const std::vector<int> edges = {0, 1, 2};
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kSnorm16, edges, false),
               std::invalid_argument);
  f.nodes = {3, 500};  // level 2 has 100 wavelets
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kSnorm16, edges, false),
               std::invalid_argument);
  f.nodes = {3, 5};
  f.details[1][2] = NAN;
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kSnorm16, edges, false),
               std::invalid_argument);
  f.details[1][2] = 70000.0f;
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kFloat16, edges, false),
               std::invalid_argument);
  EXPECT_NO_THROW(encode_set(2, std::vector{f}, Encoding::kFloat32, edges, false));
  const std::vector<int> bad_edges = {0, 2, 1};
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kFloat32, bad_edges, false),
               std::invalid_argument);
  const std::vector<int> short_edges = {0, 1};
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kFloat32, short_edges, false),
               std::invalid_argument);
  f.details.pop_back();
  EXPECT_THROW(encode_set(2, std::vector{f}, Encoding::kFloat32, edges, false),
               std::invalid_argument);
}

TEST(CoefficientSet, AllZeroItemsGetUnitScales) {
  const std::vector<SparseWaveletsF> in(2);
  const std::vector<int> edges = {0, 1, 2};
  const CoefficientSet set = encode_set(2, in, Encoding::kSnorm8, edges, false);
  EXPECT_EQ(set.scales, (std::vector<float>{1.0f, 1.0f}));
  EXPECT_EQ(set.root_scales, (std::vector<float>{1.0f, 1.0f}));
  EXPECT_EQ(set.decode(1).roots[7], 0.0f);
}

}  // namespace
}  // namespace trillium::format
