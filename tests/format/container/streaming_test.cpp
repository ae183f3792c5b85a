// The streaming reader: header and JSON first, then bands one at a time, coarse to fine, from any
// thread; and the file layout that makes a prefix of the file a coarse archive.
#include <thread>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"

namespace trillium::format {
namespace {

TEST(Streaming, BandsArriveOneAtATimeAndAddUpToTheWhole) {
  testing::ScratchDir dir("streaming");
  const ObjectArchive a = testing::synthetic_object();
  write_object_archive(dir / "a.glb", a);
  const ArchiveReader r = ArchiveReader::open(dir / "a.glb");
  EXPECT_EQ(r.kind(), ArchiveKind::kObject);
  EXPECT_EQ(r.basis(), a.basis);
  ASSERT_EQ(r.set_count(), a.visibility.size() + a.lobes.size());
  EXPECT_EQ(r.max_band_count(), 3);
  ObjectArchive head = r.read_object(0);
  for (const VisibilityTexture& v : head.visibility) {
    EXPECT_TRUE(v.coefficients.bands.empty());
    EXPECT_FALSE(v.coefficients.roots.empty());
  }
  // Sets are the visibility textures', then the lobes', in order.
  for (size_t s = 0; s < r.set_count(); ++s) {
    const SetLayout& l = r.set_layout(s);
    const bool vis = s < a.visibility.size();
    EXPECT_EQ(l.owner, vis ? SetOwner::kVisibility : SetOwner::kLobe);
    const CoefficientSet& want =
        vis ? a.visibility[s].coefficients : a.lobes[s - a.visibility.size()].slices;
    EXPECT_EQ(l.item_count, want.item_count);
    ASSERT_EQ(l.band_count(), static_cast<int>(want.bands.size()));
    for (int b = 0; b < l.band_count(); ++b) {
      EXPECT_EQ(l.bands[b].entry_count, want.bands[b].entry_count(want.item_count, want.level));
      EXPECT_GT(l.bands[b].stored_bytes, 0u);
    }
  }
  // Coarse to fine, as a renderer would upload.
  for (int b = 0; b < r.max_band_count(); ++b) {
    for (size_t s = 0; s < r.set_count(); ++s) {
      if (b >= r.set_layout(s).band_count()) continue;
      CoefficientSet& target = s < head.visibility.size()
                                   ? head.visibility[s].coefficients
                                   : head.lobes[s - head.visibility.size()].slices;
      target.bands.push_back(r.read_band(s, b));
    }
  }
  EXPECT_EQ(head.visibility, a.visibility);
  EXPECT_EQ(head.lobes, a.lobes);
  EXPECT_THROW(r.read_band(0, 3), std::out_of_range);
  EXPECT_THROW(r.read_band(9, 0), std::out_of_range);
}

TEST(Streaming, ConcurrentReadsAgree) {
  const std::vector<uint8_t> bytes = object_archive_bytes(testing::synthetic_object());
  const ArchiveReader r = ArchiveReader::from_bytes(bytes);
  std::vector<CoefficientBand> serial;
  for (size_t s = 0; s < r.set_count(); ++s) {
    for (int b = 0; b < r.set_layout(s).band_count(); ++b) serial.push_back(r.read_band(s, b));
  }
  std::vector<std::vector<CoefficientBand>> parallel(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (size_t s = 0; s < r.set_count(); ++s) {
        for (int b = 0; b < r.set_layout(s).band_count(); ++b)
          parallel[t].push_back(r.read_band(s, b));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (const auto& p : parallel) EXPECT_EQ(p, serial);
}

// Every band's bufferViews lie after all roots and scales and after every coarser band.
TEST(Streaming, FileIsOrderedCoarseToFine) {
  const std::vector<uint8_t> bytes = object_archive_bytes(testing::synthetic_object());
  const nlohmann::json j = testing::glb_json(bytes);
  const auto& views = j["bufferViews"];
  auto offset = [&](const nlohmann::json& v) {
    return views[v.get<size_t>()]["byteOffset"].get<uint64_t>();
  };
  uint64_t heads_end = 0;
  std::vector<std::pair<uint64_t, uint64_t>> band_span(8, {UINT64_MAX, 0});
  for (const auto& s : j["extensions"][kExtensionName]["coefficientSets"]) {
    for (const char* k : {"roots", "rootScales", "scales"}) {
      if (s.contains(k)) heads_end = std::max(heads_end, offset(s[k]));
    }
    for (size_t b = 0; b < s["bands"].size(); ++b) {
      for (const char* k : {"offsets", "nodes", "codes"}) {
        if (!s["bands"][b].contains(k)) continue;
        band_span[b].first = std::min(band_span[b].first, offset(s["bands"][b][k]));
        band_span[b].second = std::max(band_span[b].second, offset(s["bands"][b][k]));
      }
    }
  }
  EXPECT_LT(heads_end, band_span[0].first);
  EXPECT_LT(band_span[0].second, band_span[1].first);
  EXPECT_LT(band_span[1].second, band_span[2].first);
  // All bufferViews are 8-aligned in the file.
  for (size_t v = 0; v < views.size(); ++v) EXPECT_EQ(testing::view_file_offset(bytes, v) % 8, 0u);
}

}  // namespace
}  // namespace trillium::format
