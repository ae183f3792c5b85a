// Sparse coefficient sets (V per covered texel, rho per BRDF slice) in the GPU layout of
// shaders/gpu_layout.h, read by shaders/sparse_set.glsl.
//
// The layout mirrors format::CoefficientSet (format/container/coefficient_set.h) region for
// region: roots, per-item scales, and per band the item offsets, node ids and codes, each in
// the archive's own encoding. So the renderer can stream a band straight from the archive
// into its word range (SparseSetLayout::bands[b]) and then raise header.band_count, coarse to
// fine, without transcoding. The shader decodes a code with format::decode_code's formulas
// (float codes as they are; snorm: max(c / 32767, -1) * scale, resp. 127), in float.
//
// Memory per stored entry (node id + 3 codes): float32 16 B, float16 and snorm16 10 B, snorm8
// 7 B; per item 20 root codes (+ 8 B of scales for snorm, + 4 B of offsets per sparse band).
//
// Decision: the GPU keeps the archive's encoding (snorm16 by default) and decodes in the
// shader, rather than widening to float32 at upload. Measured by tests/bench/gl (level 5, V per
// item: k = 32: 383 B against 607 B, k = 256: 2.6 KB against 4.2 KB, 37% less; for a 1024^2
// atlas with 700k covered texels at k = 128, 0.94 GB against 1.5 GB), while the decode (a
// shift, a convert, a divide and a multiply per code) cost between nothing and +35% per
// product on llvmpipe, depending on form and k, within that machine's noise; on a GPU the
// traversal waits on these reads, so the narrower entries are expected to pay for the decode
// (to be measured on a GPU). Resident sets are best merged into one band once streamed
// (merge_bands): 1.1-1.9x faster per product than the 3-band merge on llvmpipe.
//
// Threading: pure CPU code except GpuSparseSet, which needs a current context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "format/basis/sparse_wavelets.h"
#include "format/container/coefficient_set.h"
#include "runtime/gl/resources.h"
#include "runtime/gl/upload_ring.h"
#include "shaders/gpu_layout.h"

namespace trillium::gpu {

struct WordRange {
  size_t begin = 0, end = 0;  // [begin, end) in words of SparseSetLayout::words
  size_t bytes() const { return (end - begin) * 4; }
};

// A set as the GPU holds it: the header, then `words` (the regions below, in this order).
struct SparseSetLayout {
  TrilliumSparseSetHeader header{};
  std::vector<uint32_t> words;
  int level = 0;
  int band_total = 0;  // bands in the set; header.band_count may be lower while streaming
  WordRange roots, scales;
  std::vector<WordRange> bands;  // offsets, nodes and codes of band b, contiguous

  // GPU bytes of the whole buffer (header + words).
  size_t bytes() const { return sizeof(header) + words.size() * 4; }
  // Stored entries (node + 3 codes) per band, summed over items.
  size_t entry_count(int band) const;
};

// The archive's set (format::encode_set, or read from an archive) in GPU layout: codes, node
// ids, offsets and scales are copied unchanged; a dense band's node list is written once.
// Throws std::invalid_argument on a set whose arrays do not have
// the sizes coefficient_set.h prescribes, or more than TRILLIUM_MAX_BANDS bands.
SparseSetLayout layout_coefficient_set(const format::CoefficientSet& set);

// The same set with all its bands merged into one sparse band (each item's entries in id
// order, codes copied unchanged, so every decoded value is the same). The shaders' band merge
// costs 2-3x per product with 3 bands against 1 on llvmpipe (tests/bench/gl): stream the
// bands in, then swap to the merged layout (and a TRILLIUM_SPARSE_BANDS=1 program) once all
// have arrived. Reads every band of the layout, whatever header.band_count says.
SparseSetLayout merge_bands(const SparseSetLayout& layout);

// CPU mirror of sparse_set.glsl: the floats the shaders read for one item from bands
// [0, header.band_count), merged into one list sorted by wavelet id; the same values as
// format::CoefficientSet::decode(item, band_count).
basis::SparseWaveletsF decode_item(const SparseSetLayout& layout, uint32_t item);

// A set in a GL buffer (immutable storage of the whole layout's size, GL_DYNAMIC_STORAGE_BIT so
// the header can be rewritten as bands stream in).
//
// Streaming, coarse to fine: construct with resident_bands = 0 (the header, roots and scales
// are uploaded, the shaders read no band yet: every item is its root scaling coefficients),
// then per band b in order: t = stream_band(ring, layout, b); once ring.issued(t),
// set_band_count(b + 1). The layout must stay alive until its bands are issued.
class GpuSparseSet {
 public:
  explicit GpuSparseSet(const SparseSetLayout& layout) : GpuSparseSet(layout, -1) {}
  // Uploads the header, roots, scales and bands [0, resident_bands), with header.band_count =
  // the bands uploaded; resident_bands = -1 uploads the whole layout, header as it is.
  GpuSparseSet(const SparseSetLayout& layout, int resident_bands);
  // Queues band b's words (offsets, nodes, codes) on the ring, to be copied into place.
  gl::UploadTicket stream_band(gl::UploadRing& ring, const SparseSetLayout& layout, int band) const;
  // Binds the buffer as set `set` (TRILLIUM_SET_V or TRILLIUM_SET_RHO).
  void bind(int set) const;
  // Rewrites header.band_count: the shaders read bands [0, count).
  void set_band_count(uint32_t count) const;
  const gl::Buffer& buffer() const { return buffer_; }
  size_t bytes() const { return buffer_.size(); }

 private:
  gl::Buffer buffer_;
};

}  // namespace trillium::gpu
