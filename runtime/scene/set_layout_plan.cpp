#include "runtime/scene/set_layout_plan.h"

#include <cstring>
#include <string>

#include <fmt/core.h>

namespace trillium::runtime {
namespace {

size_t words_for_bytes(size_t bytes) {
  return (bytes + 3) / 4;
}

}  // namespace

std::vector<BandShape> band_shapes(const format::CoefficientSet& set) {
  std::vector<BandShape> s;
  for (const format::CoefficientBand& b : set.bands) {
    s.push_back({b.depth_begin, b.depth_end, b.entry_count(set.item_count, set.level)});
  }
  return s;
}

gpu::SparseSetLayout plan_sparse_set(const format::CoefficientSet& head,
                                     const std::vector<BandShape>& shapes) {
  if (shapes.size() > TRILLIUM_MAX_BANDS) {
    throw ResidentSceneError(
        fmt::format("coefficient set: {} bands, the GPU layout holds at most {}", shapes.size(),
                    TRILLIUM_MAX_BANDS));
  }
  const size_t eb = format::encoding_bytes(head.encoding);
  const uint32_t per_word = static_cast<uint32_t>(4 / eb);
  const size_t items = head.item_count;
  if (head.roots.size() != 20 * items * eb) {
    throw ResidentSceneError(
        fmt::format("coefficient set: {} root bytes for {} items", head.roots.size(), items));
  }
  gpu::SparseSetLayout out;
  out.level = head.level;
  out.band_total = static_cast<int>(shapes.size());
  gpu::TrilliumSparseSetHeader& h = out.header;
  h.encoding = static_cast<uint32_t>(head.encoding);
  h.item_count = static_cast<uint32_t>(items);
  h.band_count = 0;
  h.level = static_cast<uint32_t>(head.level);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) h.offsets_base[b] = TRILLIUM_DENSE_BAND;
  // Roots, then (snorm) root scales and scales, as layout_coefficient_set() writes them.
  out.roots = {0, words_for_bytes(head.roots.size())};
  out.words.assign(out.roots.end, 0u);
  if (!head.roots.empty()) std::memcpy(out.words.data(), head.roots.data(), head.roots.size());
  h.roots_base = 0;
  if (format::encoding_has_scales(head.encoding)) {
    if (head.root_scales.size() != items || head.scales.size() != items) {
      throw ResidentSceneError(
          "coefficient set: snorm encoding without one root scale and scale per item");
    }
    out.scales.begin = out.words.size();
    out.words.resize(out.words.size() + 2 * items);
    std::memcpy(out.words.data() + out.scales.begin, head.root_scales.data(), items * 4);
    std::memcpy(out.words.data() + out.scales.begin + items, head.scales.data(), items * 4);
    out.scales.end = out.words.size();
    h.scales_base = static_cast<uint32_t>(out.scales.begin);
  } else {
    out.scales = {out.words.size(), out.words.size()};
  }
  size_t at = out.words.size();
  for (size_t b = 0; b < shapes.size(); ++b) {
    const BandShape& s = shapes[b];
    gpu::WordRange r;
    r.begin = at;
    if (head.dense) {
      const uint64_t ids = format::band_node_count(s.depth_begin, s.depth_end);
      h.dense_nodes[b] = static_cast<uint32_t>(ids);
      h.nodes_base[b] = static_cast<uint32_t>(at);
      at += ids;
    } else {
      h.offsets_base[b] = static_cast<uint32_t>(at);
      at += items + 1;
      h.nodes_base[b] = static_cast<uint32_t>(at);
      at += s.entries;
    }
    h.codes_base[b] = static_cast<uint32_t>(at * per_word);
    at += words_for_bytes(3 * s.entries * eb);
    r.end = at;
    out.bands.push_back(r);
  }
  if (at * per_word > 0xfffffff0ull) {
    throw ResidentSceneError(
        "TRL_LIMIT_WORD_OFFSET",
        fmt::format("coefficient set of {} items: {} words ({} codes a word) exceed "
                    "the layout's 32-bit indexing",
                    items, at, per_word));
  }
  out.words.resize(at, 0u);
  return out;
}

std::vector<uint32_t> band_words(const gpu::SparseSetLayout& layout, int b,
                                 const format::CoefficientBand& band) {
  const gpu::TrilliumSparseSetHeader& h = layout.header;
  const size_t items = h.item_count;
  const size_t eb = format::encoding_bytes(static_cast<format::Encoding>(h.encoding));
  const gpu::WordRange r = layout.bands.at(static_cast<size_t>(b));
  std::vector<uint32_t> w(r.end - r.begin, 0u);
  size_t at = 0;
  const bool dense = h.offsets_base[b] == TRILLIUM_DENSE_BAND;
  size_t entries = 0;
  if (dense) {
    const std::vector<uint32_t> ids =
        format::band_wavelets(layout.level, band.depth_begin, band.depth_end);
    if (ids.size() != h.dense_nodes[b]) {
      throw ResidentSceneError(fmt::format("band {}: depths [{}, {}) do not match the planned band",
                                           b, band.depth_begin, band.depth_end));
    }
    std::memcpy(w.data(), ids.data(), ids.size() * 4);
    at = ids.size();
    entries = ids.size() * items;
  } else {
    if (band.offsets.size() != items + 1 || band.nodes.size() != band.offsets.back()) {
      throw ResidentSceneError(fmt::format("band {}: {} offsets and {} nodes for {} items", b,
                                           band.offsets.size(), band.nodes.size(), items));
    }
    entries = band.nodes.size();
    if (h.nodes_base[b] - h.offsets_base[b] != items + 1 || r.end - h.nodes_base[b] < entries) {
      throw ResidentSceneError(fmt::format("band {}: {} entries, the plan has room for {}", b,
                                           entries, r.end - h.nodes_base[b]));
    }
    std::memcpy(w.data(), band.offsets.data(), (items + 1) * 4);
    at = items + 1;
    // A band may hold no entry (every item's list empty): nodes.data() may then be null, which
    // memcpy must not be given even for 0 bytes.
    if (entries > 0) std::memcpy(w.data() + at, band.nodes.data(), entries * 4);
    at += entries;
  }
  if (band.codes.size() != 3 * entries * eb ||
      at + words_for_bytes(band.codes.size()) != w.size()) {
    throw ResidentSceneError(fmt::format("band {}: {} code bytes do not fill the planned {} words",
                                         b, band.codes.size(), w.size() - at));
  }
  if (!band.codes.empty()) std::memcpy(w.data() + at, band.codes.data(), band.codes.size());
  return w;
}

void fill_band(gpu::SparseSetLayout& layout, int b, const format::CoefficientBand& band) {
  const std::vector<uint32_t> w = band_words(layout, b, band);
  std::memcpy(layout.words.data() + layout.bands[static_cast<size_t>(b)].begin, w.data(),
              w.size() * 4);
}

}  // namespace trillium::runtime
