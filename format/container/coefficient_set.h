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
// Encodings (per set):
//   float32  IEEE binary32
//   float16  IEEE binary16 (values beyond 65504 are an error at encode time, never inf)
//   snorm16  round(v / scale * 32767) as int16, scale = the item's largest |detail| (or root)
//   snorm8   round(v / scale * 127) as int8
// Roots use the same encoding with their own per-item scale (root_scales).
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
std::string_view encoding_name(Encoding e);   // "float32", "float16", "snorm16", "snorm8"
bool parse_encoding(std::string_view name, Encoding* out);
size_t encoding_bytes(Encoding e);            // bytes per coefficient

struct CoefficientBand {
  int depth_begin = 0, depth_end = 0;  // node depths [begin, end)
  std::vector<uint32_t> offsets;       // item_count + 1, or empty when dense
  std::vector<uint32_t> nodes;         // or empty when dense
  std::vector<uint8_t> codes;          // 3 * entry_count * encoding_bytes
  size_t entry_count(uint32_t item_count, int level) const;
};

struct CoefficientSet {
  int level = 0;
  uint32_t item_count = 0;
  bool dense = false;
  Encoding encoding = Encoding::kSnorm16;
  std::vector<uint8_t> roots;        // 20 * item_count * encoding_bytes
  std::vector<float> root_scales;    // item_count (snorm encodings only)
  std::vector<float> scales;         // item_count (snorm encodings only)
  std::vector<CoefficientBand> bands;

  // Decoded function of one item (all bands, or the first `band_count`).
  basis::SparseWaveletsF decode(uint32_t item, int band_count = -1) const;
};

// Builds a set from float functions. band_edges: depth boundaries, first 0, last = level
// (e.g. {0, 2, 4, 5}); dense: store every node (the functions must then hold every node, as from
// basis::sparsify of a dense vector with zeros kept). Throws std::invalid_argument on values the
// encoding cannot hold (non-finite, or beyond the float16 range).
CoefficientSet encode_set(int level, std::span<const basis::SparseWaveletsF> items,
                          Encoding encoding, std::span<const int> band_edges, bool dense);

}  // namespace trillium::format
