// Data checks of an archive: bufferView bytes (checksum, lossless stage), Draco geometry, and the
// contents of coverage bitmaps, weights, environments and coefficient sets.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>

#include <glm/common.hpp>

#include "format/basis/tree_shape.h"
#include "format/container/archive_parser.h"
#include "format/container/draco_codec.h"
#include "format/container/half_float.h"
#include "format/container/limits.h"

namespace trillium::format::detail {
namespace {

// Depth of every wavelet id at a level (shared, built once per level).
const std::vector<uint8_t>& depth_table(int level) {
  static std::mutex mutex;
  static std::unique_ptr<std::vector<uint8_t>> tables[basis::kMaxLevel + 1];
  std::lock_guard lock(mutex);
  auto& t = tables[level];
  if (!t) {
    t = std::make_unique<std::vector<uint8_t>>();
    if (level > 0) {
      const basis::TreeShape shape{level - 1};
      t->resize(shape.node_count());
      // Pre-order walk: a node's depth, then its children's.
      std::vector<std::pair<uint32_t, int>> stack;
      for (int r = basis::kRootCount - 1; r >= 0; --r) stack.push_back({shape.root_id(r), 0});
      while (!stack.empty()) {
        const auto [id, d] = stack.back();
        stack.pop_back();
        (*t)[id] = static_cast<uint8_t>(d);
        if (d < shape.depth) {
          for (int c = 3; c >= 0; --c) stack.push_back({shape.child_id(id, d, c), d + 1});
        }
      }
    }
  }
  return *t;
}

// Reports the first of many violations of one kind, with how many there were.
class Violations {
 public:
  Violations(Diagnostics& diag, std::string_view code, std::string pointer)
      : diag_(diag), code_(code), pointer_(std::move(pointer)) {}
  void add(std::string message, std::optional<uint64_t> offset) {
    if (count_++ == 0) {
      message_ = std::move(message);
      offset_ = offset;
    }
  }
  bool flush() {
    if (count_ == 0) return true;
    if (count_ > 1) message_ += " (" + std::to_string(count_ - 1) + " more like it)";
    diag_.report(code_, pointer_, message_, offset_);
    count_ = 0;
    return false;
  }

 private:
  Diagnostics& diag_;
  std::string_view code_;
  std::string pointer_;
  uint64_t count_ = 0;
  std::string message_;
  std::optional<uint64_t> offset_;
};

template <class T>
std::vector<T> from_bytes(const std::vector<uint8_t>& b) {
  std::vector<T> out(b.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), b.data(), out.size() * sizeof(T));
  return out;
}

// The file offset of element `index` of a view when it is stored uncompressed.
std::optional<uint64_t> element_offset(const ParsedArchive& p, int64_t view, uint64_t index,
                                       uint64_t size) {
  if (view < 0 || static_cast<uint64_t>(view) >= p.views.size()) return std::nullopt;
  const BufferViewInfo& v = p.views[view];
  if (v.compression != Compression::kNone || v.filter != Filter::kNone) return std::nullopt;
  return v.offset + index * size;
}

// Codes of an encoding that decode to a non-finite value or sit at the snorm minimum.
void check_codes(const ParsedArchive& p, Encoding e, const std::vector<uint8_t>& codes,
                 int64_t view, const std::string& pointer, Diagnostics& diag, bool* ok) {
  Violations bad(diag, "TRL_DATA_NON_FINITE", pointer);
  Violations minimum(diag, "TRL_DATA_SNORM_MIN", pointer);
  const size_t eb = encoding_bytes(e);
  const size_t n = codes.size() / eb;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* c = &codes[i * eb];
    switch (e) {
      case Encoding::kFloat32: {
        float v;
        std::memcpy(&v, c, 4);
        if (!std::isfinite(v))
          bad.add("code " + std::to_string(i) + " is " + std::to_string(v),
                  element_offset(p, view, i, 4));
        break;
      }
      case Encoding::kFloat16: {
        uint16_t h;
        std::memcpy(&h, c, 2);
        if (!half_is_finite(h))
          bad.add("code " + std::to_string(i) + " is a float16 NaN or infinity",
                  element_offset(p, view, i, 2));
        break;
      }
      case Encoding::kSnorm16: {
        int16_t v;
        std::memcpy(&v, c, 2);
        if (v == INT16_MIN)
          minimum.add("code " + std::to_string(i) + " is -32768", element_offset(p, view, i, 2));
        break;
      }
      case Encoding::kSnorm8:
        if (static_cast<int8_t>(*c) == INT8_MIN)
          minimum.add("code " + std::to_string(i) + " is -128", element_offset(p, view, i, 1));
        break;
    }
  }
  *ok &= bad.flush();
  minimum.flush();
}

bool check_halves(const ParsedArchive& p, const std::vector<uint16_t>& h, int64_t view,
                  const std::string& pointer, Diagnostics& diag) {
  Violations bad(diag, "TRL_DATA_NON_FINITE", pointer);
  for (size_t i = 0; i < h.size(); ++i) {
    if (!half_is_finite(h[i]))
      bad.add("value " + std::to_string(i) + " is a float16 NaN or infinity",
              element_offset(p, view, i, 2));
  }
  return bad.flush();
}

// A weight texel's R, G and B are lobe weights, which are not negative (as a material's
// constant lobeWeights, which the schema bounds at 0); -0 is 0. A is unused.
bool check_weight_signs(const ParsedArchive& p, const std::vector<uint16_t>& h, int64_t view,
                        const std::string& pointer, Diagnostics& diag) {
  Violations bad(diag, "TRL_DATA_NEGATIVE_WEIGHT", pointer);
  for (size_t i = 0; i < h.size(); ++i) {
    if (i % 4 == 3 || (h[i] & 0x8000u) == 0 || (h[i] & 0x7fffu) == 0) continue;
    bad.add("weight value " + std::to_string(i) + " (texel " + std::to_string(i / 4) +
                ", channel " + std::to_string(i % 4) + ") is negative",
            element_offset(p, view, i, 2));
  }
  return bad.flush();
}

}  // namespace

std::optional<std::vector<uint8_t>> ArchiveParser::view_bytes(int64_t view,
                                                              const std::string& pointer,
                                                              std::optional<uint64_t> expected,
                                                              Diagnostics& diag,
                                                              bool always_verify) const {
  if (view < 0) {
    if (expected && *expected == 0) return std::vector<uint8_t>();
    return std::nullopt;  // a missing reference was reported by parse()
  }
  if (static_cast<uint64_t>(view) >= p_.views.size()) return std::nullopt;
  const BufferViewInfo& v = p_.views[view];
  if (!v.usable || (expected && v.decoded_length != *expected)) return std::nullopt;
  // The view lies inside the BIN chunk, which lies inside the file: the allocation is bounded
  // by the file's size.
  std::vector<uint8_t> stored(static_cast<size_t>(v.length));
  if (!source_->read(v.offset, stored)) {
    diag.report("TRL_IO_ERROR", pointer, "cannot read bufferView " + std::to_string(view),
                v.offset);
    return std::nullopt;
  }
  if (v.has_checksum && (options_.verify_checksums || always_verify)) {
    const uint64_t actual = checksum_xxh3(stored);
    if (actual != v.checksum) {
      diag.report("TRL_CHECKSUM_MISMATCH", json_pointer("/bufferViews", view),
                  "bytes of bufferView " + std::to_string(view) + " (referred to by " + pointer +
                      ") hash to " + checksum_hex(actual) + ", the file says " +
                      checksum_hex(v.checksum),
                  v.offset);
      return std::nullopt;
    }
  }
  std::vector<uint8_t> decoded;
  if (v.compression == Compression::kZstd) {
    std::string reason;
    if (!zstd_decompress(stored, v.decoded_length, &decoded, &reason)) {
      diag.report("TRL_COMPRESSION_INVALID", json_pointer("/bufferViews", view),
                  "bufferView " + std::to_string(view) + ": " + reason, v.offset);
      return std::nullopt;
    }
  } else {
    decoded = std::move(stored);
  }
  if (v.filter == Filter::kByteShuffle && v.element_size > 1) {
    std::vector<uint8_t> out(decoded.size());
    byte_unshuffle(decoded, v.element_size, out);
    decoded = std::move(out);
  }
  return decoded;
}

bool ArchiveParser::verify_view_checksum(int64_t view, const std::string& pointer,
                                         Diagnostics& diag) const {
  if (view < 0 || static_cast<uint64_t>(view) >= p_.views.size()) return false;
  const BufferViewInfo& v = p_.views[view];
  if (!v.usable || !v.has_checksum) return false;
  // Within the BIN chunk: bounded by the file's size.
  std::vector<uint8_t> stored(static_cast<size_t>(v.length));
  if (!source_->read(v.offset, stored)) {
    diag.report("TRL_IO_ERROR", pointer, "cannot read bufferView " + std::to_string(view),
                v.offset);
    return false;
  }
  const uint64_t actual = checksum_xxh3(stored);
  if (actual != v.checksum) {
    diag.report("TRL_CHECKSUM_MISMATCH", pointer,
                "bytes of bufferView " + std::to_string(view) + " hash to " + checksum_hex(actual) +
                    ", the file says " + checksum_hex(v.checksum),
                v.offset);
    return false;
  }
  return true;
}

bool ArchiveParser::load_primitive(size_t index, Primitive* out, Diagnostics& diag) const {
  const PrimitiveInfo& info = p_.primitives.at(index);
  if (!info.usable) return false;
  const std::string dptr = info.pointer + "/extensions/KHR_draco_mesh_compression";
  auto bytes = view_bytes(info.draco_view, dptr + "/bufferView", std::nullopt, diag,
                          options_.verify_draco_checksums);
  if (!bytes) return false;
  const std::string atlas = "TEXCOORD_" + std::to_string(info.atlas_texcoord);
  Primitive prim;
  std::string reason;
  if (!decode_draco(*bytes, info.draco_attributes, atlas, &prim, &reason, limits::kMaxVertices,
                    limits::kMaxTriangles)) {
    diag.report("TRL_DRACO_DECODE", dptr, "the Draco payload does not decode: " + reason,
                p_.views[info.draco_view].offset);
    return false;
  }
  bool ok = true;
  const uint64_t n = prim.positions.size();
  for (const auto& [semantic, accessor] : info.attributes) {
    const AccessorInfo& a = p_.accessors[accessor];
    if (!info.draco_attributes.count(semantic)) continue;
    if (a.count != n) {
      diag.report("TRL_DRACO_COUNT_MISMATCH", json_pointer(info.pointer + "/attributes", semantic),
                  "accessor " + std::to_string(accessor) + " declares " + std::to_string(a.count) +
                      " elements; the Draco payload decodes to " + std::to_string(n) + " vertices");
      ok = false;
    }
  }
  const AccessorInfo& idx = p_.accessors[info.indices];
  if (idx.count != prim.indices.size()) {
    diag.report("TRL_DRACO_COUNT_MISMATCH", info.pointer + "/indices",
                "accessor " + std::to_string(info.indices) + " declares " +
                    std::to_string(idx.count) + " indices; the Draco payload decodes to " +
                    std::to_string(prim.indices.size()));
    ok = false;
  }
  const uint64_t capacity = idx.component_type == 5121   ? 256
                            : idx.component_type == 5123 ? 65536
                                                         : 1ull << 32;
  if (n > capacity) {
    diag.report("TRL_DRACO_COUNT_MISMATCH", info.pointer + "/indices",
                std::to_string(n) + " vertices cannot be indexed with componentType " +
                    std::to_string(idx.component_type));
    ok = false;
  }
  const AccessorInfo& pos = p_.accessors[info.attributes.at("POSITION")];
  glm::vec3 lo = prim.positions[0], hi = prim.positions[0];
  for (const glm::vec3& v : prim.positions) {
    lo = glm::min(lo, v);
    hi = glm::max(hi, v);
  }
  for (int c = 0; c < 3 && pos.min.size() == 3 && pos.max.size() == 3; ++c) {
    if (static_cast<float>(pos.min[c]) != lo[c] || static_cast<float>(pos.max[c]) != hi[c]) {
      diag.report("TRL_DRACO_BOUNDS", json_pointer("/accessors", info.attributes.at("POSITION")),
                  "POSITION min/max differ from the decoded positions' bounds on axis " +
                      std::to_string(c) + " (declared [" + std::to_string(pos.min[c]) + ", " +
                      std::to_string(pos.max[c]) + "], decoded [" + std::to_string(lo[c]) + ", " +
                      std::to_string(hi[c]) + "])");
      ok = false;
      break;
    }
  }
  prim.name = info.name;
  prim.material = static_cast<int>(info.material);
  prim.visibility = static_cast<int>(info.visibility);
  prim.draco = std::move(*bytes);
  *out = std::move(prim);
  return ok;
}

bool ArchiveParser::load_visibility_coverage(size_t index, VisibilityTexture* out,
                                             Diagnostics& diag) const {
  const VisibilityInfo& v = p_.visibility.at(index);
  const uint64_t texels = uint64_t{v.width} * v.height;
  auto bytes = view_bytes(v.coverage, v.pointer + "/coverage", (texels + 7) / 8, diag);
  if (!bytes) return false;
  uint64_t covered = 0;
  for (uint64_t i = 0; i < texels / 8; ++i) covered += std::popcount((*bytes)[i]);
  if (texels % 8) {
    const uint8_t last = bytes->back();
    const uint8_t mask = static_cast<uint8_t>((1u << (texels % 8)) - 1);
    covered += std::popcount(static_cast<uint8_t>(last & mask));
    if (last & ~mask) {
      diag.report("TRL_DATA_COVERAGE_PADDING", v.pointer + "/coverage",
                  "bits beyond the " + std::to_string(texels) + " texels are set",
                  element_offset(p_, v.coverage, bytes->size() - 1, 1));
    }
  }
  bool ok = true;
  if (v.set >= 0 && covered != p_.sets[v.set].item_count) {
    diag.report("TRL_COUNT_MISMATCH", v.pointer + "/coefficients",
                std::to_string(covered) + " covered texels, but coefficient set " +
                    std::to_string(v.set) + " has " + std::to_string(p_.sets[v.set].item_count) +
                    " items");
    ok = false;
  }
  out->width = v.width;
  out->height = v.height;
  out->coverage = std::move(*bytes);
  return ok;
}

bool ArchiveParser::load_weights(size_t index, WeightTexture* out, Diagnostics& diag) const {
  const WeightInfo& w = p_.weights.at(index);
  auto bytes = view_bytes(w.view, w.pointer + "/bufferView",
                          uint64_t{w.lobe_count} * w.height * w.width * 8, diag);
  if (!bytes) return false;
  out->width = w.width;
  out->height = w.height;
  out->lobe_count = w.lobe_count;
  out->coordinates = w.coordinates;
  out->texels = from_bytes<uint16_t>(*bytes);
  const bool finite = check_halves(p_, out->texels, w.view, w.pointer + "/bufferView", diag);
  return check_weight_signs(p_, out->texels, w.view, w.pointer + "/bufferView", diag) && finite;
}

bool ArchiveParser::load_prefiltered(PrefilteredEnvironment* out, Diagnostics& diag) const {
  const LightInfo& L = p_.light;
  if (!L.has_prefiltered) return false;
  const std::string ptr = kExtPointer + "/lighting/prefiltered/bufferView";
  auto bytes = view_bytes(L.prefiltered_view, ptr, L.prefiltered.texel_value_count() * 2, diag);
  if (!bytes) return false;
  *out = L.prefiltered;
  out->texels = from_bytes<uint16_t>(*bytes);
  return check_halves(p_, out->texels, L.prefiltered_view, ptr, diag);
}

bool ArchiveParser::load_set_head(size_t index, CoefficientSet* out, Diagnostics& diag) const {
  const SetInfo& s = p_.sets.at(index);
  if (!s.usable) return false;
  const size_t eb = encoding_bytes(s.encoding);
  const bool scaled = encoding_has_scales(s.encoding);
  out->level = s.level;
  out->item_count = s.item_count;
  out->dense = s.dense;
  out->encoding = s.encoding;
  out->bands.clear();
  auto roots = view_bytes(s.roots, s.pointer + "/roots",
                          uint64_t{s.item_count} * basis::kRootCount * eb, diag);
  if (!roots) return false;
  bool ok = true;
  check_codes(p_, s.encoding, *roots, s.roots, s.pointer + "/roots", diag, &ok);
  out->roots = std::move(*roots);
  out->root_scales.clear();
  out->scales.clear();
  if (scaled) {
    for (auto [view, key, target] : {std::tuple{s.root_scales, "/rootScales", &out->root_scales},
                                     std::tuple{s.scales, "/scales", &out->scales}}) {
      auto bytes = view_bytes(view, s.pointer + key, uint64_t{s.item_count} * 4, diag);
      if (!bytes) return false;
      *target = from_bytes<float>(*bytes);
      Violations bad(diag, "TRL_DATA_SCALE", s.pointer + key);
      for (size_t i = 0; i < target->size(); ++i) {
        const float x = (*target)[i];
        if (!(std::isfinite(x) && x > 0.0f)) {
          bad.add("the scale of item " + std::to_string(i) + " is " + std::to_string(x) +
                      "; snorm scales are finite and positive",
                  element_offset(p_, view, i, 4));
        }
      }
      ok &= bad.flush();
    }
  }
  return ok;
}

bool ArchiveParser::load_band(size_t index, size_t band, CoefficientBand* out,
                              Diagnostics& diag) const {
  const SetInfo& s = p_.sets.at(index);
  if (!s.usable || band >= s.bands.size()) return false;
  const BandInfo& b = s.bands[band];
  const size_t eb = encoding_bytes(s.encoding);
  out->depth_begin = b.depth_begin;
  out->depth_end = b.depth_end;
  out->offsets.clear();
  out->nodes.clear();
  bool ok = true;
  if (!s.dense) {
    auto offsets =
        view_bytes(b.offsets, b.pointer + "/offsets", (uint64_t{s.item_count} + 1) * 4, diag);
    auto nodes = view_bytes(b.nodes, b.pointer + "/nodes", b.entry_count * 4, diag);
    if (!offsets || !nodes) return false;
    out->offsets = from_bytes<uint32_t>(*offsets);
    out->nodes = from_bytes<uint32_t>(*nodes);
    // Offsets: from 0, never decreasing, ending at entryCount.
    Violations bad_offsets(diag, "TRL_DATA_OFFSETS", b.pointer + "/offsets");
    const std::vector<uint32_t>& off = out->offsets;
    if (off.front() != 0)
      bad_offsets.add("offsets[0] is " + std::to_string(off.front()) + ", not 0",
                      element_offset(p_, b.offsets, 0, 4));
    for (size_t i = 1; i < off.size(); ++i) {
      if (off[i] < off[i - 1]) {
        bad_offsets.add("offsets decrease at item " + std::to_string(i - 1) + " (" +
                            std::to_string(off[i - 1]) + " then " + std::to_string(off[i]) + ")",
                        element_offset(p_, b.offsets, i, 4));
      }
    }
    if (off.back() != b.entry_count) {
      bad_offsets.add("the last offset is " + std::to_string(off.back()) + ", entryCount is " +
                          std::to_string(b.entry_count),
                      element_offset(p_, b.offsets, off.size() - 1, 4));
    }
    if (!bad_offsets.flush()) return false;
    // Nodes: valid ids of the band's depths, strictly increasing within each item.
    const std::vector<uint8_t>& depth = depth_table(s.level);
    Violations range(diag, "TRL_DATA_NODE_RANGE", b.pointer + "/nodes");
    Violations depths(diag, "TRL_DATA_NODE_DEPTH", b.pointer + "/nodes");
    Violations order(diag, "TRL_DATA_NODE_ORDER", b.pointer + "/nodes");
    for (uint32_t item = 0; item < s.item_count; ++item) {
      for (uint32_t e = off[item]; e < off[item + 1]; ++e) {
        const uint32_t id = out->nodes[e];
        if (id >= depth.size()) {
          range.add("node " + std::to_string(id) + " of item " + std::to_string(item) +
                        " is beyond the " + std::to_string(depth.size()) + " wavelets of level " +
                        std::to_string(s.level),
                    element_offset(p_, b.nodes, e, 4));
          continue;
        }
        if (depth[id] < b.depth_begin || depth[id] >= b.depth_end) {
          depths.add("node " + std::to_string(id) + " of item " + std::to_string(item) +
                         " has depth " + std::to_string(depth[id]) + ", outside the band's [" +
                         std::to_string(b.depth_begin) + ", " + std::to_string(b.depth_end) + ")",
                     element_offset(p_, b.nodes, e, 4));
        }
        if (e > off[item] && id <= out->nodes[e - 1]) {
          order.add("node " + std::to_string(id) + " follows " + std::to_string(out->nodes[e - 1]) +
                        " in item " + std::to_string(item),
                    element_offset(p_, b.nodes, e, 4));
        }
      }
    }
    ok &= range.flush();
    ok &= depths.flush();
    ok &= order.flush();
  }
  auto codes = view_bytes(b.codes, b.pointer + "/codes", b.entry_count * 3 * eb, diag);
  if (!codes) return false;
  check_codes(p_, s.encoding, *codes, b.codes, b.pointer + "/codes", diag, &ok);
  out->codes = std::move(*codes);
  return ok;
}

bool ArchiveParser::load_set(size_t index, int bands, CoefficientSet* out,
                             Diagnostics& diag) const {
  if (!load_set_head(index, out, diag)) return false;
  const SetInfo& s = p_.sets[index];
  const size_t n = bands < 0 ? s.bands.size() : std::min<size_t>(bands, s.bands.size());
  bool ok = true;
  for (size_t b = 0; b < n; ++b) {
    CoefficientBand band;
    ok &= load_band(index, b, &band, diag);
    out->bands.push_back(std::move(band));
  }
  return ok;
}

void ArchiveParser::check_all_data(Diagnostics& diag,
                                   const std::function<void(size_t, size_t)>& progress) const {
  if (over_budget_) return;
  size_t total = p_.primitives.size() + p_.visibility.size() + p_.weights.size() + 1;
  for (const SetInfo& s : p_.sets) total += 1 + s.bands.size();
  size_t done = 0;
  auto step = [&] {
    ++done;
    if (progress) progress(done, total);
  };
  for (size_t i = 0; i < p_.primitives.size(); ++i, step()) {
    Primitive prim;
    load_primitive(i, &prim, diag);
  }
  for (size_t i = 0; i < p_.visibility.size(); ++i, step()) {
    VisibilityTexture v;
    load_visibility_coverage(i, &v, diag);
  }
  for (size_t i = 0; i < p_.weights.size(); ++i, step()) {
    WeightTexture w;
    load_weights(i, &w, diag);
  }
  if (p_.light.has_prefiltered) {
    PrefilteredEnvironment e;
    load_prefiltered(&e, diag);
  }
  step();
  for (size_t s = 0; s < p_.sets.size(); ++s) {
    CoefficientSet head;
    const bool ok = load_set_head(s, &head, diag);
    step();
    for (size_t b = 0; b < p_.sets[s].bands.size(); ++b, step()) {
      CoefficientBand band;
      if (ok) load_band(s, b, &band, diag);
    }
  }
}

}  // namespace trillium::format::detail
