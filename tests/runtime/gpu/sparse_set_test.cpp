// Sparse sets in the GPU layout: the archive's sets (format::encode_set) laid out and decoded
// on the CPU as the archive decodes them, a hand-made archive set, malformed sets, and GLSL's
// decoding (sparse_set.glsl) against the CPU mirror, bit for bit, for every encoding, dense and
// sparse bands, and a streamed prefix of bands.
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/gl/program.h"
#include "runtime/gl/upload_ring.h"
#include "runtime/gpu/sparse_set.h"
#include "tests/runtime/gl/gl_test_context.h"
#include "tests/runtime/gpu/gpu_test_support.h"

namespace trillium::gpu {
namespace {

using basis::HaarBasis;
using basis::SparseWaveletsF;
using format::Encoding;

std::vector<SparseWaveletsF> random_items(int level, int count, uint64_t seed, size_t k_max) {
  std::mt19937_64 rng(seed);
  const HaarBasis& b = HaarBasis::at_level(level);
  std::vector<SparseWaveletsF> items;
  for (int i = 0; i < count; ++i) {
    const size_t k = std::uniform_int_distribution<size_t>(0, k_max)(rng);
    items.push_back(basis::convert<float>(testing::random_function(b, rng, k, 1.0)));
  }
  return items;
}

// Every node of the basis, with random values: the input of a dense set.
std::vector<SparseWaveletsF> dense_items(int level, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> n;
  std::vector<SparseWaveletsF> items(static_cast<size_t>(count));
  for (auto& f : items) {
    for (float& r : f.roots) r = n(rng);
    for (uint32_t w = 0; w < HaarBasis::at_level(level).wavelet_count(); ++w) {
      f.nodes.push_back(w);
      f.details.push_back({n(rng), n(rng), n(rng)});
    }
  }
  return items;
}

TEST(SparseSet, Float32RoundTripsExactlyThroughBands) {
  const int edges[] = {0, 2, 3, 5};
  const auto items = random_items(5, 30, 1, 300);
  const SparseSetLayout s =
      layout_coefficient_set(format::encode_set(5, items, Encoding::kFloat32, edges, false));
  EXPECT_EQ(s.band_total, 3);
  EXPECT_EQ(s.header.band_count, 3u);
  size_t entries = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const SparseWaveletsF d = decode_item(s, uint32_t(i));
    EXPECT_EQ(d.roots, items[i].roots);
    EXPECT_EQ(d.nodes, items[i].nodes);
    EXPECT_EQ(d.details, items[i].details);
    entries += items[i].size();
  }
  EXPECT_EQ(s.entry_count(0) + s.entry_count(1) + s.entry_count(2), entries);
  // 16 bytes per entry, 80 per item of roots, 4 per item and band of offsets (+ 4 per band).
  EXPECT_EQ(s.words.size() * 4, entries * 16 + items.size() * (80 + 3 * 4) + 3 * 4);
}

// decode_item (what the shader reads) is the archive's own decoding, bit for bit, for every
// encoding and every resident-band prefix.
TEST(SparseSet, DecodesAsTheArchiveDoesForEveryEncoding) {
  const int edges[] = {0, 1, 2, 4};
  const auto items = random_items(4, 20, 2, 200);
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    const format::CoefficientSet set = format::encode_set(4, items, e, edges, false);
    SparseSetLayout s = layout_coefficient_set(set);
    for (uint32_t bands = 1; bands <= 3; ++bands) {
      s.header.band_count = bands;
      for (uint32_t i = 0; i < items.size(); ++i) {
        const SparseWaveletsF got = decode_item(s, i), want = set.decode(i, int(bands));
        EXPECT_EQ(got.roots, want.roots) << "encoding " << int(e) << ", item " << i;
        EXPECT_EQ(got.nodes, want.nodes) << "encoding " << int(e) << ", item " << i;
        EXPECT_EQ(got.details, want.details) << "encoding " << int(e) << ", item " << i;
      }
    }
  }
}

TEST(SparseSet, MergingBandsKeepsEveryDecodedValue) {
  const int edges[] = {0, 2, 4, 5};
  const auto items = random_items(5, 25, 13, 300);
  for (Encoding e : {Encoding::kFloat32, Encoding::kSnorm16, Encoding::kSnorm8}) {
    const SparseSetLayout s = layout_coefficient_set(format::encode_set(5, items, e, edges, false));
    const SparseSetLayout m = merge_bands(s);
    EXPECT_EQ(m.band_total, 1);
    EXPECT_EQ(m.header.band_count, 1u);
    EXPECT_EQ(m.entry_count(0), s.entry_count(0) + s.entry_count(1) + s.entry_count(2));
    EXPECT_LT(m.bytes(), s.bytes());  // one offsets array instead of three
    for (uint32_t i = 0; i < items.size(); ++i) {
      const SparseWaveletsF a = decode_item(s, i), b = decode_item(m, i);
      EXPECT_EQ(a.roots, b.roots);
      EXPECT_EQ(a.nodes, b.nodes);
      EXPECT_EQ(a.details, b.details);
    }
  }
  const int dense_edges[] = {0, 1, 2};
  const SparseSetLayout d = layout_coefficient_set(
      format::encode_set(2, dense_items(2, 4, 14), Encoding::kFloat16, dense_edges, true));
  const SparseSetLayout dm = merge_bands(d);
  for (uint32_t i = 0; i < 4; ++i) EXPECT_EQ(decode_item(d, i).details, decode_item(dm, i).details);
}

TEST(SparseSet, DenseBandsListTheirNodesOnce) {
  const int edges[] = {0, 1, 2};
  const auto items = dense_items(2, 5, 3);
  const SparseSetLayout s =
      layout_coefficient_set(format::encode_set(2, items, Encoding::kFloat32, edges, true));
  EXPECT_EQ(s.header.offsets_base[0], TRILLIUM_DENSE_BAND);
  EXPECT_EQ(s.header.dense_nodes[0], 20u);
  EXPECT_EQ(s.header.dense_nodes[1], 80u);
  for (size_t i = 0; i < items.size(); ++i) {
    const SparseWaveletsF d = decode_item(s, uint32_t(i));
    EXPECT_EQ(d.nodes, items[i].nodes);
    EXPECT_EQ(d.details, items[i].details);
  }
  // A node an item lacks is stored (and read) as zeros.
  auto missing = items;
  missing[2].nodes.pop_back();
  missing[2].details.pop_back();
  const SparseSetLayout m =
      layout_coefficient_set(format::encode_set(2, missing, Encoding::kFloat32, edges, true));
  const SparseWaveletsF d = decode_item(m, 2);
  EXPECT_EQ(d.nodes.back(), items[2].nodes.back());
  EXPECT_EQ(d.details.back(), (std::array<float, 3>{0.0f, 0.0f, 0.0f}));
}

// A set written by hand as an archive holds it: 2 items, level 2, snorm16, bands [0,1), [1,2).
TEST(SparseSet, LaysOutAnArchiveSetByteForByte) {
  format::CoefficientSet set;
  set.level = 2;
  set.item_count = 2;
  set.encoding = Encoding::kSnorm16;
  auto le16 = [](std::vector<uint8_t>& out, int16_t v) {
    out.push_back(uint8_t(uint16_t(v) & 0xff));
    out.push_back(uint8_t(uint16_t(v) >> 8));
  };
  for (int i = 0; i < 2; ++i) {
    for (int r = 0; r < 20; ++r) le16(set.roots, int16_t(i == 0 ? r * 1000 : -r * 1000));
  }
  set.root_scales = {2.0f, 4.0f};
  set.scales = {1.0f, 0.5f};
  format::CoefficientBand b0, b1;
  b0.depth_begin = 0, b0.depth_end = 1;
  b0.offsets = {0, 1, 1};  // item 0: node 0; item 1: none
  b0.nodes = {0};
  for (int16_t v : {32767, -32767, 0}) le16(b0.codes, v);
  b1.depth_begin = 1, b1.depth_end = 2;
  b1.offsets = {0, 1, 3};  // item 0: node 1; item 1: nodes 2, 6
  b1.nodes = {1, 2, 6};
  for (int16_t v : {100, 200, 300, 1, 2, 3, -32767, 16384, 7}) le16(b1.codes, v);
  set.bands = {b0, b1};
  const SparseSetLayout s = layout_coefficient_set(set);
  const SparseWaveletsF i0 = decode_item(s, 0), i1 = decode_item(s, 1);
  // max(c / 32767, -1) * scale, in float (format/container/coefficient_set.h).
  EXPECT_EQ(i0.roots[3], 3000.0f / 32767.0f * 2.0f);
  EXPECT_EQ(i1.roots[19], -19000.0f / 32767.0f * 4.0f);
  ASSERT_EQ(i0.nodes, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(i0.details[0][0], 1.0f);
  EXPECT_EQ(i0.details[0][1], -1.0f);
  EXPECT_EQ(i0.details[1][2], 300.0f / 32767.0f);
  ASSERT_EQ(i1.nodes, (std::vector<uint32_t>{2, 6}));
  EXPECT_EQ(i1.details[1][0], -0.5f);
  EXPECT_EQ(i1.details[1][1], 16384.0f / 32767.0f * 0.5f);
  for (uint32_t i = 0; i < 2; ++i) {
    EXPECT_EQ(decode_item(s, i).details, set.decode(i).details);
    EXPECT_EQ(decode_item(s, i).roots, set.decode(i).roots);
  }
  EXPECT_EQ(s.entry_count(0), 1u);
  EXPECT_EQ(s.entry_count(1), 3u);
  // Streaming: with only band 0 resident an item shows its coarse entries only.
  SparseSetLayout prefix = s;
  prefix.header.band_count = 1;
  EXPECT_EQ(decode_item(prefix, 0).nodes, (std::vector<uint32_t>{0}));
  EXPECT_TRUE(decode_item(prefix, 1).nodes.empty());
}

TEST(SparseSet, RejectsMalformedSets) {
  const int edges[] = {0, 1, 3};
  const auto items = random_items(3, 4, 4, 40);
  const format::CoefficientSet good =
      format::encode_set(3, items, Encoding::kSnorm16, edges, false);
  EXPECT_NO_THROW(layout_coefficient_set(good));
  auto bad = [&](auto mutate) {
    format::CoefficientSet s = good;
    mutate(s);
    EXPECT_THROW(layout_coefficient_set(s), std::invalid_argument);
  };
  bad([](auto& s) { s.roots.pop_back(); });
  bad([](auto& s) { s.scales.pop_back(); });
  bad([](auto& s) { s.bands[1].offsets.pop_back(); });
  bad([](auto& s) { s.bands[1].codes.push_back(0); });
  bad([](auto& s) { s.bands[1].nodes.push_back(3); });
  bad([](auto& s) { s.bands[1].offsets[1] = s.bands[1].offsets.back() + 1; });  // decreasing
  bad([](auto& s) { s.bands.resize(9, s.bands[0]); });
}

using gl::testing::GlTest;

// GLSL decodes and merges exactly what decode_item() returns.
void expect_gpu_decodes(const gl::Program& probe, const SparseSetLayout& layout, int set_index,
                        const char* what) {
  const GpuSparseSet set(layout);
  const uint32_t items = layout.header.item_count;
  const uint32_t stride = 21 + 4 * 700;
  const gl::Buffer out(size_t(items) * stride * 4, 0);
  set.bind(set_index);
  out.bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  probe.set("u_set", uint32_t(set_index));
  probe.set("u_items", items);
  probe.set("u_stride", stride);
  probe.dispatch((items + 15) / 16);
  const auto words = out.read_all<uint32_t>();
  for (uint32_t i = 0; i < items; ++i) {
    const SparseWaveletsF want = decode_item(layout, i);
    const uint32_t* w = words.data() + size_t(i) * stride;
    ASSERT_EQ(w[0], want.size()) << what << ", item " << i;
    for (int r = 0; r < 20; ++r) {
      float v;
      std::memcpy(&v, &w[1 + r], 4);
      EXPECT_EQ(v, want.roots[r]) << what << ", item " << i << ", root " << r;
    }
    for (size_t k = 0; k < want.size(); ++k) {
      EXPECT_EQ(w[21 + 4 * k], want.nodes[k]) << what << ", item " << i << ", entry " << k;
      for (int l = 0; l < 3; ++l) {
        float v;
        std::memcpy(&v, &w[21 + 4 * k + 1 + l], 4);
        EXPECT_EQ(v, want.details[k][l]) << what << ", item " << i << ", entry " << k;
      }
    }
  }
}

TEST_F(GlTest, GlslReadsSetsExactlyAsTheCpuMirror) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program probe = gl::Program::compute(lib, "sparse_probe.comp.glsl");
  const int edges[] = {0, 2, 3, 5};
  const auto items = random_items(5, 37, 8, 600);
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    const SparseSetLayout s = layout_coefficient_set(format::encode_set(5, items, e, edges, false));
    expect_gpu_decodes(probe, s, TRILLIUM_SET_V, "sparse");
    expect_gpu_decodes(probe, s, TRILLIUM_SET_RHO, "sparse, rho slot");
    SparseSetLayout prefix = s;
    prefix.header.band_count = 2;  // a streamed prefix: bands 0 and 1 resident
    expect_gpu_decodes(probe, prefix, TRILLIUM_SET_V, "two resident bands");
  }
  const int dense_edges[] = {0, 1, 2, 3};
  const SparseSetLayout dense = layout_coefficient_set(
      format::encode_set(3, dense_items(3, 6, 9), Encoding::kSnorm8, dense_edges, true));
  expect_gpu_decodes(probe, dense, TRILLIUM_SET_RHO, "dense");
}

TEST_F(GlTest, BandsStreamedThroughTheUploadRingReadAsTheWholeSet) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program probe = gl::Program::compute(lib, "sparse_probe.comp.glsl");
  const int edges[] = {0, 2, 4, 5};
  const auto items = random_items(5, 21, 12, 400);
  const SparseSetLayout layout =
      layout_coefficient_set(format::encode_set(5, items, Encoding::kSnorm16, edges, false));
  const GpuSparseSet set(layout, 0);  // roots only
  gl::UploadRing ring(16 << 10);      // 4 KiB chunks, smaller than a band
  const uint32_t stride = 21 + 4 * 450;
  const gl::Buffer out(size_t(21) * stride * 4, 0);
  set.bind(TRILLIUM_SET_V);
  out.bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  probe.set("u_set", 0u);
  probe.set("u_items", 21u);
  probe.set("u_stride", stride);
  for (int b = 0; b <= layout.band_total; ++b) {
    if (b > 0) {
      const gl::UploadTicket t = set.stream_band(ring, layout, b - 1);
      while (!ring.issued(t)) ring.pump();
      set.set_band_count(uint32_t(b));
    }
    probe.dispatch(2);
    const auto words = out.read_all<uint32_t>();
    SparseSetLayout want = layout;
    want.header.band_count = uint32_t(b);
    for (uint32_t i = 0; i < 21; ++i) {
      const SparseWaveletsF w = decode_item(want, i);
      ASSERT_EQ(words[i * stride], w.size()) << "bands " << b << ", item " << i;
      for (size_t k = 0; k < w.size(); ++k) {
        ASSERT_EQ(words[i * stride + 21 + 4 * k], w.nodes[k]);
        float v;
        std::memcpy(&v, &words[i * stride + 21 + 4 * k + 3], 4);
        ASSERT_EQ(v, w.details[k][2]);
      }
    }
  }
  EXPECT_GT(ring.stats().chunks, 3u);
}

TEST_F(GlTest, RaisingTheBandCountStreamsBandsIn) {
  const gl::ShaderLibrary lib = gl::testing::test_library();
  const gl::Program probe = gl::Program::compute(lib, "sparse_probe.comp.glsl");
  const int edges[] = {0, 1, 2, 4};
  const auto items = random_items(4, 5, 10, 100);
  SparseSetLayout s =
      layout_coefficient_set(format::encode_set(4, items, Encoding::kSnorm16, edges, false));
  s.header.band_count = 1;
  const GpuSparseSet set(s);
  const uint32_t stride = 21 + 4 * 200;
  const gl::Buffer out(5 * stride * 4, 0);
  set.bind(TRILLIUM_SET_V);
  out.bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  probe.set("u_set", 0u);
  probe.set("u_items", 5u);
  probe.set("u_stride", stride);
  for (uint32_t bands = 1; bands <= 3; ++bands) {
    set.set_band_count(bands);
    probe.dispatch(1);
    const auto words = out.read_all<uint32_t>();
    SparseSetLayout want = s;
    want.header.band_count = bands;
    for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(words[i * stride], decode_item(want, i).size());
  }
}

}  // namespace
}  // namespace trillium::gpu
