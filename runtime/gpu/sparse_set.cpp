#include "runtime/gpu/sparse_set.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "format/container/coefficient_set.h"

namespace trillium::gpu {
namespace {

using format::Encoding;

// Appends `bytes` to `words` padded to a whole word; returns the word range.
WordRange append_bytes(std::vector<uint32_t>& words, const uint8_t* bytes, size_t n) {
  WordRange r;
  r.begin = words.size();
  words.resize(words.size() + (n + 3) / 4, 0u);
  if (n > 0) std::memcpy(words.data() + r.begin, bytes, n);
  r.end = words.size();
  return r;
}

WordRange append_words(std::vector<uint32_t>& words, std::span<const uint32_t> v) {
  WordRange r;
  r.begin = words.size();
  words.insert(words.end(), v.begin(), v.end());
  r.end = words.size();
  return r;
}

uint32_t to_u32(size_t v, const char* what) {
  if (v > 0xfffffff0u) throw std::invalid_argument(std::string(what) + " exceeds 32-bit indexing");
  return static_cast<uint32_t>(v);
}

// One item's entries in band `b` of a laid-out set: its first node slot, how many, and the code
// index of the first (a dense band holds every node of the band for every item).
struct ItemEntries {
  uint32_t first = 0, count = 0, code0 = 0;
};

ItemEntries item_entries(const SparseSetLayout& s, uint32_t b, uint32_t item) {
  const TrilliumSparseSetHeader& h = s.header;
  ItemEntries r;
  if (h.offsets_base[b] == TRILLIUM_DENSE_BAND) {
    r.first = 0;
    r.count = h.dense_nodes[b];
    r.code0 = h.codes_base[b] + 3 * item * r.count;
  } else {
    r.first = s.words[h.offsets_base[b] + item];
    r.count = s.words[h.offsets_base[b] + item + 1] - r.first;
    r.code0 = h.codes_base[b] + 3 * r.first;
  }
  return r;
}

}  // namespace

size_t SparseSetLayout::entry_count(int band) const {
  const uint32_t ob = header.offsets_base[band];
  if (ob == TRILLIUM_DENSE_BAND) return size_t(header.dense_nodes[band]) * header.item_count;
  return words[ob + header.item_count];
}

SparseSetLayout layout_coefficient_set(const format::CoefficientSet& set) {
  const Encoding e = set.encoding;
  const size_t eb = format::encoding_bytes(e);
  const size_t items = set.item_count;
  const std::string where = "coefficient set (level " + std::to_string(set.level) + ", " +
                            std::to_string(items) + " items)";
  if (set.bands.size() > TRILLIUM_MAX_BANDS) {
    throw std::invalid_argument(where + ": " + std::to_string(set.bands.size()) +
                                " bands, the GPU layout holds at most " +
                                std::to_string(TRILLIUM_MAX_BANDS));
  }
  if (set.roots.size() != 20 * items * eb) {
    throw std::invalid_argument(where + ": roots hold " + std::to_string(set.roots.size()) +
                                " bytes, expected " + std::to_string(20 * items * eb));
  }
  SparseSetLayout out;
  out.level = set.level;
  out.band_total = static_cast<int>(set.bands.size());
  TrilliumSparseSetHeader& h = out.header;
  h.encoding = static_cast<uint>(e);
  h.item_count = to_u32(items, "item count");
  h.band_count = static_cast<uint>(set.bands.size());
  h.level = static_cast<uint>(set.level);
  const uint32_t per_word = static_cast<uint32_t>(4 / eb);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) h.offsets_base[b] = TRILLIUM_DENSE_BAND;

  out.roots = append_bytes(out.words, set.roots.data(), set.roots.size());
  h.roots_base = to_u32(out.roots.begin * per_word, "roots");
  if (format::encoding_has_scales(e)) {
    if (set.root_scales.size() != items || set.scales.size() != items) {
      throw std::invalid_argument(where + ": " + std::to_string(set.root_scales.size()) +
                                  " root scales and " + std::to_string(set.scales.size()) +
                                  " scales, expected one per item");
    }
    // Verbatim: root_scales, then scales.
    std::vector<uint32_t> scales(2 * items);
    std::memcpy(scales.data(), set.root_scales.data(), items * 4);
    std::memcpy(scales.data() + items, set.scales.data(), items * 4);
    out.scales = append_words(out.words, scales);
    h.scales_base = to_u32(out.scales.begin, "scales");
  } else {
    out.scales = {out.words.size(), out.words.size()};
  }

  for (size_t b = 0; b < set.bands.size(); ++b) {
    const format::CoefficientBand& band = set.bands[b];
    const std::string bw = where + ", band " + std::to_string(b);
    WordRange range;
    range.begin = out.words.size();
    size_t entries = 0;
    if (set.dense) {
      const std::vector<uint32_t> ids =
          format::band_wavelets(set.level, band.depth_begin, band.depth_end);
      entries = ids.size() * items;
      h.dense_nodes[b] = to_u32(ids.size(), "dense band");
      h.nodes_base[b] = to_u32(append_words(out.words, ids).begin, "nodes");
    } else {
      if (band.offsets.size() != items + 1) {
        throw std::invalid_argument(bw + ": " + std::to_string(band.offsets.size()) +
                                    " offsets, expected " + std::to_string(items + 1));
      }
      entries = band.offsets.back();
      if (band.nodes.size() != entries || band.offsets.front() != 0) {
        throw std::invalid_argument(bw + ": " + std::to_string(band.nodes.size()) +
                                    " node ids for offsets ending at " + std::to_string(entries));
      }
      for (size_t i = 0; i < items; ++i) {
        if (band.offsets[i] > band.offsets[i + 1]) {
          throw std::invalid_argument(bw + ": offsets decrease at item " + std::to_string(i));
        }
      }
      h.offsets_base[b] = to_u32(append_words(out.words, band.offsets).begin, "offsets");
      h.nodes_base[b] = to_u32(append_words(out.words, band.nodes).begin, "nodes");
    }
    if (band.codes.size() != 3 * entries * eb) {
      throw std::invalid_argument(bw + ": " + std::to_string(band.codes.size()) +
                                  " code bytes, expected " + std::to_string(3 * entries * eb));
    }
    h.codes_base[b] = to_u32(
        append_bytes(out.words, band.codes.data(), band.codes.size()).begin * per_word, "codes");
    range.end = out.words.size();
    out.bands.push_back(range);
  }
  to_u32(out.words.size() * per_word, "set size");
  return out;
}

basis::SparseWaveletsF decode_item(const SparseSetLayout& s, uint32_t item) {
  const TrilliumSparseSetHeader& h = s.header;
  if (item >= h.item_count) {
    throw std::out_of_range("decode_item: item " + std::to_string(item) + " of " +
                            std::to_string(h.item_count));
  }
  const Encoding e = static_cast<Encoding>(h.encoding);
  const auto* bytes = reinterpret_cast<const uint8_t*>(s.words.data());
  const size_t eb = format::encoding_bytes(e);
  float root_scale = 1.0f, detail_scale = 1.0f;
  if (format::encoding_has_scales(e)) {
    std::memcpy(&root_scale, &s.words[h.scales_base + item], 4);
    std::memcpy(&detail_scale, &s.words[h.scales_base + h.item_count + item], 4);
  }
  basis::SparseWaveletsF out;
  for (uint32_t r = 0; r < 20; ++r) {
    out.roots[r] =
        format::decode_code(e, bytes + size_t(h.roots_base + 20 * item + r) * eb, root_scale);
  }
  struct Entry {
    uint32_t node;
    std::array<float, 3> d;
  };
  std::vector<Entry> entries;
  for (uint32_t b = 0; b < h.band_count; ++b) {
    const ItemEntries r = item_entries(s, b, item);
    for (uint32_t j = 0; j < r.count; ++j) {
      Entry en;
      en.node = s.words[h.nodes_base[b] + r.first + j];
      for (uint32_t l = 0; l < 3; ++l) {
        en.d[l] = format::decode_code(e, bytes + size_t(r.code0 + 3 * j + l) * eb, detail_scale);
      }
      entries.push_back(en);
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.node < b.node; });
  for (const Entry& en : entries) {
    out.nodes.push_back(en.node);
    out.details.push_back(en.d);
  }
  return out;
}

SparseSetLayout merge_bands(const SparseSetLayout& s) {
  const TrilliumSparseSetHeader& h = s.header;
  const Encoding e = static_cast<Encoding>(h.encoding);
  const size_t eb = format::encoding_bytes(e);
  const auto* bytes = reinterpret_cast<const uint8_t*>(s.words.data());
  // Rebuild the archive-side arrays (roots and scales as they are) with one band, then lay it
  // out again: one code path for every layout.
  format::CoefficientSet set;
  set.level = s.level;
  set.item_count = h.item_count;
  set.dense = false;
  set.encoding = e;
  set.roots.assign(bytes + size_t(h.roots_base) * eb,
                   bytes + size_t(h.roots_base) * eb + 20 * size_t(h.item_count) * eb);
  if (format::encoding_has_scales(e)) {
    const float* scales = reinterpret_cast<const float*>(s.words.data() + h.scales_base);
    set.root_scales.assign(scales, scales + h.item_count);
    set.scales.assign(scales + h.item_count, scales + 2 * size_t(h.item_count));
  }
  format::CoefficientBand band;
  band.depth_begin = 0;
  band.depth_end = s.level;
  band.offsets.push_back(0);
  struct Entry {
    uint32_t node;
    const uint8_t* codes;
  };
  std::vector<Entry> entries;
  for (uint32_t item = 0; item < h.item_count; ++item) {
    entries.clear();
    for (int b = 0; b < s.band_total; ++b) {
      const ItemEntries r = item_entries(s, static_cast<uint32_t>(b), item);
      for (uint32_t j = 0; j < r.count; ++j) {
        entries.push_back(
            {s.words[h.nodes_base[b] + r.first + j], bytes + size_t(r.code0 + 3 * j) * eb});
      }
    }
    std::sort(entries.begin(), entries.end(),
              [](const Entry& a, const Entry& b) { return a.node < b.node; });
    for (const Entry& en : entries) {
      band.nodes.push_back(en.node);
      band.codes.insert(band.codes.end(), en.codes, en.codes + 3 * eb);
    }
    band.offsets.push_back(to_u32(band.nodes.size(), "entries"));
  }
  if (s.level > 0) set.bands.push_back(std::move(band));
  return layout_coefficient_set(set);
}

GpuSparseSet::GpuSparseSet(const SparseSetLayout& layout, int resident_bands) {
  // Everything (header as it is), or everything up to the end of the last resident band; later
  // bands stay zero until streamed.
  TrilliumSparseSetHeader header = layout.header;
  size_t words = layout.words.size();
  if (resident_bands >= 0) {
    const int bands = std::min(resident_bands, layout.band_total);
    header.band_count = static_cast<uint32_t>(bands);
    words = bands > 0 ? layout.bands[size_t(bands - 1)].end : layout.scales.end;
  }
  std::vector<std::byte> data(layout.bytes(), std::byte{0});
  std::memcpy(data.data(), &header, sizeof(header));
  if (words > 0) std::memcpy(data.data() + sizeof(header), layout.words.data(), words * 4);
  buffer_ = gl::Buffer(data.size(), GL_DYNAMIC_STORAGE_BIT, data.data(), "sparse set");
}

gl::UploadTicket GpuSparseSet::stream_band(gl::UploadRing& ring, const SparseSetLayout& layout,
                                           int band) const {
  if (band < 0 || band >= layout.band_total) {
    throw std::out_of_range("stream_band: band " + std::to_string(band) + " of " +
                            std::to_string(layout.band_total));
  }
  const WordRange r = layout.bands[size_t(band)];
  const uint32_t* src = layout.words.data() + r.begin;
  return ring.upload_buffer(
      buffer_, sizeof(TrilliumSparseSetHeader) + r.begin * 4, r.bytes(),
      [src](std::span<std::byte> out, size_t offset) {
        std::memcpy(out.data(), reinterpret_cast<const std::byte*>(src) + offset, out.size());
      });
}

void GpuSparseSet::bind(int set) const {
  buffer_.bind_storage(static_cast<GLuint>(TRILLIUM_BINDING_SETS + set));
}

void GpuSparseSet::set_band_count(uint32_t count) const {
  buffer_.write(offsetof(TrilliumSparseSetHeader, band_count), &count, sizeof(count));
}

}  // namespace trillium::gpu
