// A set of spherical functions in the Haar basis, as stored in an archive: one function per
// "item" (a covered texel of a visibility texture, a view slice of a BRDF lobe, a colour channel
// of a rotated environment), all at one basis level.
//
// Layout, coarse to fine so a reader can stream and render a prefix:
//
//   roots      item_count x 20       root scaling coefficients (always kept), encoded
//   scales     item_count            per-item scale of the snorm encodings (else empty)
//   bands[b]   the wavelet nodes of depth band_edges[b] <= depth < band_edges[b + 1]:
//     offsets  item_count + 1        entries of item i are [offsets[i], offsets[i + 1])
//                                    (empty when dense: every item has every node of the band)
//     nodes    entry_count           wavelet ids (tree_shape.h), increasing within an item
//                                    (empty when dense: the band's ids in increasing order)
//     codes    3 x entry_count       the three wavelet coefficients of each entry, encoded
//
// A wavelet's depth is the depth of its tree node: 0 for the 20 roots' wavelets ... level - 1.
// The bands partition [0, level): band_edges = {0, e_1, ..., level}, strictly increasing (a
// level-0 set has no wavelets and no bands).
//
// Encodings (per set), c the stored code, s the item's scale, v the value (binary32 arithmetic):
//   float32  IEEE binary32                         v = c
//   float16  IEEE binary16 (values beyond 65504    v = c
//            are an error at encode time, never inf)
//   snorm16  c = round(v / s * 32767) as int16,    v = max(c / 32767, -1) * s
//            s = the item's largest |detail|
//   snorm8   c = round(v / s * 127) as int8        v = max(c / 127, -1) * s
// (round: half away from zero; an all-zero item has s = 1). Roots use the same encoding with
// their own per-item scale (root_scales, the item's largest |root|). The worst-case error is
// half a code step: s / 65534 (snorm16), s / 254 (snorm8), 2^-11 |v| (float16, normal range).
//
// The set holds encoded values exactly as in the file, so write -> read is bit-exact; decode()
// turns them into floats.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "format/basis/sparse_wavelets.h"

namespace trillium::format {

enum class Encoding : uint8_t { kFloat32 = 0, kFloat16 = 1, kSnorm16 = 2, kSnorm8 = 3 };
std::string_view encoding_name(Encoding e);  // "float32", "float16", "snorm16", "snorm8"
bool parse_encoding(std::string_view name, Encoding* out);
size_t encoding_bytes(Encoding e);  // bytes per coefficient
inline bool encoding_has_scales(Encoding e) {
  return e == Encoding::kSnorm16 || e == Encoding::kSnorm8;
}
// Decodes one little-endian code (the formulas above); scale is ignored for float encodings.
float decode_code(Encoding e, const uint8_t* code, float scale);

struct CoefficientBand {
  int depth_begin = 0, depth_end = 0;  // node depths [begin, end)
  std::vector<uint32_t> offsets;       // item_count + 1, or empty when dense
  std::vector<uint32_t> nodes;         // or empty when dense
  std::vector<uint8_t> codes;          // 3 * entry_count * encoding_bytes
  // offsets.back() (sparse), item_count x the band's node count (dense).
  size_t entry_count(uint32_t item_count, int level) const;
  bool operator==(const CoefficientBand&) const = default;
};

struct CoefficientSet {
  int level = 0;
  uint32_t item_count = 0;
  bool dense = false;
  Encoding encoding = Encoding::kSnorm16;
  std::vector<uint8_t> roots;      // 20 * item_count * encoding_bytes
  std::vector<float> root_scales;  // item_count (snorm encodings only)
  std::vector<float> scales;       // item_count (snorm encodings only)
  std::vector<CoefficientBand> bands;

  // Decoded function of one item (all bands, or the first `band_count`). Dense sets give every
  // node of the decoded bands, zeros included.
  basis::SparseWaveletsF decode(uint32_t item, int band_count = -1) const;
  bool operator==(const CoefficientSet&) const = default;
};

// Builds a set from float functions. band_edges: depth boundaries, first 0, last = level
// (e.g. {0, 2, 4, 5}); dense: store every node of every band (nodes an item lacks are stored as
// zeros). Items must have strictly increasing node ids below the level's wavelet count. Throws
// std::invalid_argument on malformed input and on values the encoding cannot hold (non-finite,
// or beyond the float16 range).
CoefficientSet encode_set(int level, std::span<const basis::SparseWaveletsF> items,
                          Encoding encoding, std::span<const int> band_edges, bool dense);

// Number of wavelets of depth [depth_begin, depth_end) at a level: 20 (4^end - 4^begin) / 3.
uint64_t band_node_count(int depth_begin, int depth_end);
// Depth of a wavelet id at a level (id < 20 (4^level - 1) / 3), O(level).
int wavelet_depth(int level, uint32_t wavelet);
// The wavelet ids of depth [depth_begin, depth_end), increasing (the dense layout's node list).
std::vector<uint32_t> band_wavelets(int level, int depth_begin, int depth_end);

}  // namespace trillium::format
