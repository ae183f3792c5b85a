// One invocation per item of set u_set: the item's roots and its merged entry stream as the
// triple products read them (sparse_set.glsl), as raw words:
//   out[item * u_stride + 0]        entry count n
//   out[... + 1 + r], r < 20        root r (float bits)
//   out[... + 21 + 4 j + 0..3]      entry j: node id, then its 3 coefficients (float bits)
#version 450 core
layout(local_size_x = 16) in;

#include "gpu_layout.h"
#include "sparse_set.glsl"

layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE) writeonly buffer Out { uint words[]; } out_;
uniform uint u_set;
uniform uint u_items;
uniform uint u_stride;

void probe(const uint s, uint item) {
  uint base = item * u_stride;
  vec2 f = trillium_set_scales(s, item);
  for (uint r = 0u; r < 20u; ++r) out_.words[base + 1u + r] = floatBitsToUint(trillium_set_root(s, item, r, f.x));
  TrilliumCursor c;
  trillium_cursor_init(s, item, c);
  uint n = 0u;
  for (;;) {
    uint id = trillium_cursor_head(c);
    if (id == TRILLIUM_END_OF_LIST) break;
    vec3 d;
    bool took = trillium_cursor_take(s, c, id, f.y, d);
    uint at = base + 21u + 4u * n;
    if (at + 3u >= base + u_stride || !took) break;
    out_.words[at] = id;
    out_.words[at + 1u] = floatBitsToUint(d.x);
    out_.words[at + 2u] = floatBitsToUint(d.y);
    out_.words[at + 3u] = floatBitsToUint(d.z);
    ++n;
  }
  out_.words[base] = n;
}

void main() {
  uint item = gl_GlobalInvocationID.x;
  if (item >= u_items) return;
  if (u_set == 0u) {
    probe(0u, item);
  } else {
    probe(1u, item);
  }
}
