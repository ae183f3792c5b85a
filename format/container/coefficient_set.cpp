#include "format/container/coefficient_set.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "format/basis/tree_shape.h"
#include "format/container/half_float.h"
#include "format/container/limits.h"

namespace trillium::format {

static_assert(std::endian::native == std::endian::little,
              "archives are little-endian; this code stores host-order values directly");

namespace {

using basis::kRootCount;

uint32_t wavelet_count(int level) {
  return basis::TreeShape{level}.internal_count();
}

// The snorm scale of a set of values: their largest magnitude (a float, so exact), 1 for zero.
float snorm_scale(float max_abs) {
  return max_abs > 0.0f ? max_abs : 1.0f;
}

void put_code(Encoding e, float v, float scale, uint8_t* out) {
  switch (e) {
    case Encoding::kFloat32:
      std::memcpy(out, &v, 4);
      return;
    case Encoding::kFloat16: {
      if (!(std::fabs(v) <= kHalfMax)) {
        throw std::invalid_argument("value " + std::to_string(v) +
                                    " is beyond the float16 range (65504)");
      }
      const uint16_t h = float_to_half(v);
      std::memcpy(out, &h, 2);
      return;
    }
    case Encoding::kSnorm16: {
      const double q =
          std::clamp(std::round(double{v} / double{scale} * 32767.0), -32767.0, 32767.0);
      const int16_t c = static_cast<int16_t>(q);
      std::memcpy(out, &c, 2);
      return;
    }
    case Encoding::kSnorm8: {
      const double q = std::clamp(std::round(double{v} / double{scale} * 127.0), -127.0, 127.0);
      const int8_t c = static_cast<int8_t>(q);
      std::memcpy(out, &c, 1);
      return;
    }
  }
}

void check_finite(float v, const char* what, size_t item) {
  if (!std::isfinite(v)) {
    throw std::invalid_argument(std::string("non-finite ") + what + " in item " +
                                std::to_string(item));
  }
}

void check_edges(int level, std::span<const int> edges) {
  if (edges.empty() || edges.front() != 0 || edges.back() != level) {
    throw std::invalid_argument("band edges must start at 0 and end at the level (" +
                                std::to_string(level) + ")");
  }
  for (size_t i = 1; i < edges.size(); ++i) {
    if (edges[i] <= edges[i - 1]) {
      throw std::invalid_argument("band edges must be strictly increasing");
    }
  }
}

void dfs_band(const basis::TreeShape& shape, uint32_t id, int depth, int begin, int end,
              std::vector<uint32_t>& out) {
  if (depth >= begin) out.push_back(id);
  if (depth + 1 >= end || depth >= shape.depth) return;
  for (int c = 0; c < 4; ++c)
    dfs_band(shape, shape.child_id(id, depth, c), depth + 1, begin, end, out);
}

}  // namespace

std::string_view encoding_name(Encoding e) {
  switch (e) {
    case Encoding::kFloat32:
      return "float32";
    case Encoding::kFloat16:
      return "float16";
    case Encoding::kSnorm16:
      return "snorm16";
    case Encoding::kSnorm8:
      return "snorm8";
  }
  return "float32";
}

bool parse_encoding(std::string_view name, Encoding* out) {
  for (Encoding e :
       {Encoding::kFloat32, Encoding::kFloat16, Encoding::kSnorm16, Encoding::kSnorm8}) {
    if (name == encoding_name(e)) {
      *out = e;
      return true;
    }
  }
  return false;
}

size_t encoding_bytes(Encoding e) {
  switch (e) {
    case Encoding::kFloat32:
      return 4;
    case Encoding::kFloat16:
      return 2;
    case Encoding::kSnorm16:
      return 2;
    case Encoding::kSnorm8:
      return 1;
  }
  return 4;
}

float decode_code(Encoding e, const uint8_t* code, float scale) {
  switch (e) {
    case Encoding::kFloat32: {
      float v;
      std::memcpy(&v, code, 4);
      return v;
    }
    case Encoding::kFloat16: {
      uint16_t h;
      std::memcpy(&h, code, 2);
      return half_to_float(h);
    }
    case Encoding::kSnorm16: {
      int16_t c;
      std::memcpy(&c, code, 2);
      return std::max(static_cast<float>(c) / 32767.0f, -1.0f) * scale;
    }
    case Encoding::kSnorm8: {
      int8_t c;
      std::memcpy(&c, code, 1);
      return std::max(static_cast<float>(c) / 127.0f, -1.0f) * scale;
    }
  }
  return 0.0f;
}

uint64_t band_node_count(int depth_begin, int depth_end) {
  if (depth_end <= depth_begin) return 0;
  return uint64_t{kRootCount} * (basis::pow4(depth_end) - basis::pow4(depth_begin)) / 3;
}

int wavelet_depth(int level, uint32_t wavelet) {
  return basis::decode_node(basis::TreeShape{level - 1}, wavelet).depth;
}

std::vector<uint32_t> band_wavelets(int level, int depth_begin, int depth_end) {
  std::vector<uint32_t> ids;
  if (level <= 0 || depth_end <= depth_begin) return ids;
  const basis::TreeShape shape{level - 1};
  ids.reserve(static_cast<size_t>(band_node_count(depth_begin, depth_end)));
  for (int r = 0; r < kRootCount; ++r) {
    dfs_band(shape, shape.root_id(r), 0, depth_begin, std::min(depth_end, level), ids);
  }
  return ids;
}

size_t CoefficientBand::entry_count(uint32_t item_count, int) const {
  if (!offsets.empty()) return offsets.back();
  // Dense: every node of the band for every item.
  return static_cast<size_t>(item_count * band_node_count(depth_begin, depth_end));
}

basis::SparseWaveletsF CoefficientSet::decode(uint32_t item, int band_count) const {
  if (item >= item_count) {
    throw std::out_of_range("item " + std::to_string(item) + " of a set of " +
                            std::to_string(item_count));
  }
  const size_t eb = encoding_bytes(encoding);
  const bool scaled = encoding_has_scales(encoding);
  if (roots.size() != size_t{item_count} * kRootCount * eb ||
      (scaled && (root_scales.size() != item_count || scales.size() != item_count))) {
    throw std::out_of_range("coefficient set arrays do not match its item count");
  }
  basis::SparseWaveletsF f;
  const float root_scale = scaled ? root_scales[item] : 1.0f;
  for (int r = 0; r < kRootCount; ++r) {
    f.roots[r] = decode_code(encoding, &roots[(size_t{item} * kRootCount + r) * eb], root_scale);
  }
  const float scale = scaled ? scales[item] : 1.0f;
  const size_t nb = band_count < 0 ? bands.size() : std::min<size_t>(band_count, bands.size());
  std::vector<std::pair<uint32_t, std::array<float, 3>>> entries;
  for (size_t b = 0; b < nb; ++b) {
    const CoefficientBand& band = bands[b];
    auto push = [&](uint32_t node, size_t entry) {
      if ((entry + 1) * 3 * eb > band.codes.size()) {
        throw std::out_of_range("band codes shorter than its entries");
      }
      std::array<float, 3> d;
      for (int l = 0; l < 3; ++l)
        d[l] = decode_code(encoding, &band.codes[(entry * 3 + l) * eb], scale);
      entries.emplace_back(node, d);
    };
    if (dense) {
      const std::vector<uint32_t> ids = band_wavelets(level, band.depth_begin, band.depth_end);
      for (size_t j = 0; j < ids.size(); ++j) push(ids[j], size_t{item} * ids.size() + j);
    } else {
      if (band.offsets.size() != size_t{item_count} + 1) {
        throw std::out_of_range("band offsets do not match the item count");
      }
      const uint32_t begin = band.offsets[item], end = band.offsets[item + 1];
      if (begin > end || end > band.nodes.size())
        throw std::out_of_range("band offsets out of range");
      for (uint32_t e = begin; e < end; ++e) push(band.nodes[e], e);
    }
  }
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  f.nodes.reserve(entries.size());
  f.details.reserve(entries.size());
  for (const auto& [node, d] : entries) {
    f.nodes.push_back(node);
    f.details.push_back(d);
  }
  return f;
}

CoefficientSet encode_set(int level, std::span<const basis::SparseWaveletsF> items,
                          Encoding encoding, std::span<const int> band_edges, bool dense) {
  if (level < 0 || level > basis::kMaxLevel) {
    throw std::invalid_argument("basis level " + std::to_string(level) + " outside 0.." +
                                std::to_string(basis::kMaxLevel));
  }
  if (items.size() > limits::kMaxItems) {
    throw std::invalid_argument("more than " + std::to_string(limits::kMaxItems) + " items");
  }
  if (level == 0 && band_edges.size() == 1 && band_edges[0] == 0) {
    // A level-0 set has no wavelets: the single edge {0} describes no band.
  } else {
    check_edges(level, band_edges);
  }
  const uint32_t wcount = wavelet_count(level);
  const size_t eb = encoding_bytes(encoding);
  const bool scaled = encoding_has_scales(encoding);

  CoefficientSet set;
  set.level = level;
  set.item_count = static_cast<uint32_t>(items.size());
  set.dense = dense;
  set.encoding = encoding;
  set.roots.resize(items.size() * kRootCount * eb);
  if (scaled) {
    set.root_scales.resize(items.size());
    set.scales.resize(items.size());
  }
  // Node depths are needed per entry; the items are validated while they are computed.
  std::vector<std::vector<uint8_t>> depths(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    const basis::SparseWaveletsF& f = items[i];
    if (f.details.size() != f.nodes.size()) {
      throw std::invalid_argument("item " + std::to_string(i) + ": " +
                                  std::to_string(f.nodes.size()) + " nodes but " +
                                  std::to_string(f.details.size()) + " detail triples");
    }
    float root_max = 0.0f, detail_max = 0.0f;
    for (float r : f.roots) {
      check_finite(r, "root coefficient", i);
      root_max = std::max(root_max, std::fabs(r));
    }
    depths[i].resize(f.nodes.size());
    for (size_t k = 0; k < f.nodes.size(); ++k) {
      if (f.nodes[k] >= wcount || (k > 0 && f.nodes[k] <= f.nodes[k - 1])) {
        throw std::invalid_argument("item " + std::to_string(i) +
                                    ": node ids must be increasing "
                                    "and below " +
                                    std::to_string(wcount) + " (node " +
                                    std::to_string(f.nodes[k]) + ")");
      }
      depths[i][k] = static_cast<uint8_t>(wavelet_depth(level, f.nodes[k]));
      for (float d : f.details[k]) {
        check_finite(d, "wavelet coefficient", i);
        detail_max = std::max(detail_max, std::fabs(d));
      }
    }
    const float rs = scaled ? snorm_scale(root_max) : 1.0f;
    const float ds = scaled ? snorm_scale(detail_max) : 1.0f;
    if (scaled) {
      set.root_scales[i] = rs;
      set.scales[i] = ds;
    }
    for (int r = 0; r < kRootCount; ++r)
      put_code(encoding, f.roots[r], rs, &set.roots[(i * kRootCount + r) * eb]);
  }

  for (size_t b = 0; b + 1 < band_edges.size(); ++b) {
    CoefficientBand band;
    band.depth_begin = band_edges[b];
    band.depth_end = band_edges[b + 1];
    const std::vector<uint32_t> ids =
        dense ? band_wavelets(level, band.depth_begin, band.depth_end) : std::vector<uint32_t>{};
    if (dense) {
      const uint64_t entries = uint64_t{ids.size()} * items.size();
      if (entries > limits::kMaxBandEntries) throw std::invalid_argument("dense band too large");
      band.codes.assign(static_cast<size_t>(entries) * 3 * eb, 0);
    } else {
      band.offsets.reserve(items.size() + 1);
      band.offsets.push_back(0);
    }
    for (size_t i = 0; i < items.size(); ++i) {
      const basis::SparseWaveletsF& f = items[i];
      const float ds = scaled ? set.scales[i] : 1.0f;
      size_t cursor = 0;  // dense: position in ids (both lists increase)
      for (size_t k = 0; k < f.nodes.size(); ++k) {
        if (depths[i][k] < band.depth_begin || depths[i][k] >= band.depth_end) continue;
        size_t entry;
        if (dense) {
          while (ids[cursor] != f.nodes[k]) ++cursor;
          entry = i * ids.size() + cursor;
        } else {
          if (band.nodes.size() >= limits::kMaxBandEntries) {
            throw std::invalid_argument("band has more than 2^32 - 1 entries");
          }
          entry = band.nodes.size();
          band.nodes.push_back(f.nodes[k]);
          band.codes.resize(band.codes.size() + 3 * eb);
        }
        for (int l = 0; l < 3; ++l)
          put_code(encoding, f.details[k][l], ds, &band.codes[(entry * 3 + l) * eb]);
      }
      if (!dense) band.offsets.push_back(static_cast<uint32_t>(band.nodes.size()));
    }
    set.bands.push_back(std::move(band));
  }
  // Dense zeros must be encoded zeros: all encodings store 0 as all-zero bytes.
  return set;
}

}  // namespace trillium::format
