// Reading the two sparse coefficient sets (V at TRILLIUM_SET_V, rho at TRILLIUM_SET_RHO) laid
// out as gpu_layout.h describes, and merging an item's bands into one increasing stream of
// wavelet ids. CPU mirror: runtime/gpu/sparse_set.h (decode_item gives the same floats).
//
//   trillium_set_scales(s, item)        (root scale, detail scale) of an item (1 for floats)
//   trillium_set_root(s, item, r, rs)   root scaling coefficient r of an item
//   trillium_cursor_init(s, item, c)    positions a cursor at the item's first entry per band
//   trillium_cursor_head(c)             smallest wavelet id not yet taken (END_OF_LIST if none)
//   trillium_cursor_take(s, c, id, f, coeff)  if the head is `id`: its 3 coefficients, advance
//
// Bands are depth ranges, so in depth-first order their entries interleave: the cursor keeps
// one position per band and merges them. TRILLIUM_SPARSE_BANDS (default TRILLIUM_MAX_BANDS)
// bounds the bands a shader reads; compile with the set's band count to keep the cursor small.
// The set index `s` must be a constant (0 or 1) at every call site: arrays of buffer blocks
// take dynamically uniform indices only.
#ifndef TRILLIUM_SPARSE_SET_GLSL
#define TRILLIUM_SPARSE_SET_GLSL

#include "gpu_layout.h"

#ifndef TRILLIUM_SPARSE_BANDS
#define TRILLIUM_SPARSE_BANDS TRILLIUM_MAX_BANDS
#endif

layout(std430, binding = TRILLIUM_BINDING_SETS) readonly restrict buffer TrilliumSparseSet {
  TrilliumSparseSetHeader header;
  uint words[];
} trillium_sets[2];

// Scalar k of the set's words viewed as an array of the encoding's codes, decoded with the
// item's scale as format::decode_code does: float codes as they are, snorm codes as
// max(c / 32767, -1) * scale (snorm16) or max(c / 127, -1) * scale (snorm8).
float trillium_set_code(uint s, uint k, float scale) {
  uint encoding = trillium_sets[s].header.encoding;
  if (encoding == TRILLIUM_ENCODING_FLOAT32) return uintBitsToFloat(trillium_sets[s].words[k]);
  if (encoding == TRILLIUM_ENCODING_SNORM16) {
    uint w = trillium_sets[s].words[k >> 1u];
    float c = float(int(w << (16u - 16u * (k & 1u))) >> 16);
    return max(c / 32767.0, -1.0) * scale;
  }
  if (encoding == TRILLIUM_ENCODING_FLOAT16) {
    uint w = trillium_sets[s].words[k >> 1u];
    return unpackHalf2x16(w >> (16u * (k & 1u))).x;
  }
  uint w = trillium_sets[s].words[k >> 2u];  // TRILLIUM_ENCODING_SNORM8
  float c = float(int(w << (24u - 8u * (k & 3u))) >> 24);
  return max(c / 127.0, -1.0) * scale;
}

// (root scale, detail scale) of an item; 1 for the float encodings.
vec2 trillium_set_scales(uint s, uint item) {
  uint encoding = trillium_sets[s].header.encoding;
  if (encoding == TRILLIUM_ENCODING_FLOAT32 || encoding == TRILLIUM_ENCODING_FLOAT16) {
    return vec2(1.0);
  }
  uint base = trillium_sets[s].header.scales_base;
  uint items = trillium_sets[s].header.item_count;
  return vec2(uintBitsToFloat(trillium_sets[s].words[base + item]),
              uintBitsToFloat(trillium_sets[s].words[base + items + item]));
}

float trillium_set_root(uint s, uint item, uint r, float root_scale) {
  return trillium_set_code(s, trillium_sets[s].header.roots_base + 20u * item + r, root_scale);
}

// One item's entries, per band: the word index of the next node id (npos) and of the end
// (nend), the code index of its coefficients minus 3 * npos (cdelta, modulo 2^32), and the id
// at npos (head, END_OF_LIST when the band is exhausted).
struct TrilliumCursor {
  uint npos[TRILLIUM_SPARSE_BANDS];
  uint nend[TRILLIUM_SPARSE_BANDS];
  uint cdelta[TRILLIUM_SPARSE_BANDS];
  uint head[TRILLIUM_SPARSE_BANDS];
};

// The cursor over bands [0, min(band_count, max_bands)) of an item and, with cap > 0, only its
// first cap nodes in band order (coarse bands whole, then a prefix of the band where the cap
// falls): the renderer's budgets.
void trillium_cursor_init_budget(uint s, uint item, uint max_bands, uint cap,
                                 out TrilliumCursor c) {
  uint bands = min(trillium_sets[s].header.band_count, max_bands);
  uint remaining = cap;
  for (int b = 0; b < TRILLIUM_SPARSE_BANDS; ++b) {
    c.npos[b] = 0u;
    c.nend[b] = 0u;
    c.cdelta[b] = 0u;
    c.head[b] = TRILLIUM_END_OF_LIST;
    if (uint(b) >= bands) continue;
    uint ob = trillium_sets[s].header.offsets_base[b];
    uint nb = trillium_sets[s].header.nodes_base[b];
    uint origin;
    if (ob == TRILLIUM_DENSE_BAND) {
      uint n = trillium_sets[s].header.dense_nodes[b];
      c.npos[b] = nb;
      c.nend[b] = nb + n;
      origin = trillium_sets[s].header.codes_base[b] + 3u * item * n;
    } else {
      uint e0 = trillium_sets[s].words[ob + item];
      uint e1 = trillium_sets[s].words[ob + item + 1u];
      c.npos[b] = nb + e0;
      c.nend[b] = nb + e1;
      origin = trillium_sets[s].header.codes_base[b] + 3u * e0;
    }
    c.cdelta[b] = origin - 3u * c.npos[b];
    if (cap > 0u) {
      uint take = min(c.nend[b] - c.npos[b], remaining);
      c.nend[b] = c.npos[b] + take;
      remaining -= take;
    }
    if (c.npos[b] < c.nend[b]) c.head[b] = trillium_sets[s].words[c.npos[b]];
  }
}

void trillium_cursor_init(uint s, uint item, out TrilliumCursor c) {
  trillium_cursor_init_budget(s, item, 0xffffffffu, 0u, c);
}

uint trillium_cursor_head(TrilliumCursor c) {
  uint m = c.head[0];
  for (int b = 1; b < TRILLIUM_SPARSE_BANDS; ++b) m = min(m, c.head[b]);
  return m;
}

bool trillium_cursor_take(uint s, inout TrilliumCursor c, uint id, float scale, out vec3 coeff) {
  // Bands partition the depths, so at most one band's head is `id`; every band is visited
  // (no early exit) so that compilers can unroll the loop and keep the cursor in registers.
  coeff = vec3(0.0);
  bool took = false;
  for (int b = 0; b < TRILLIUM_SPARSE_BANDS; ++b) {
    if (c.head[b] == id) {
      uint k = 3u * c.npos[b] + c.cdelta[b];
      coeff = vec3(trillium_set_code(s, k, scale), trillium_set_code(s, k + 1u, scale),
                   trillium_set_code(s, k + 2u, scale));
      c.npos[b] += 1u;
      c.head[b] =
          c.npos[b] < c.nend[b] ? trillium_sets[s].words[c.npos[b]] : TRILLIUM_END_OF_LIST;
      took = true;
    }
  }
  return took;
}

#endif  // TRILLIUM_SPARSE_SET_GLSL
