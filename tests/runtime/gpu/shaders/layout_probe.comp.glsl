// Reads every field of the shared structs through GLSL's std430 layout and writes them out as
// raw 32-bit words in declaration order, so a test can compare them with the C++ structs.
#version 450 core
layout(local_size_x = 1) in;

#define TRILLIUM_TRIPLE_LOOKUP
#include "gpu_layout.h"
#include "sparse_set.glsl"

layout(std430, binding = TRILLIUM_BINDING_HAAR_NODES) readonly buffer Nodes {
  TrilliumHaarNode nodes[];
};
layout(std430, binding = TRILLIUM_BINDING_LOOKUP_NODES) readonly buffer Lookup {
  TrilliumLookupNode lookup[];
};
layout(std430, binding = TRILLIUM_BINDING_BASIS_ROOTS) readonly buffer Roots {
  TrilliumBasisInfo info;
  TrilliumRootNode roots[20];
};
layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE) writeonly buffer Out { uint words[]; } out_;

uniform uint u_node;
uint at = 0u;
void put(float v) { out_.words[at++] = floatBitsToUint(v); }
void put(uint v) { out_.words[at++] = v; }
void put(vec4 v) { put(v.x); put(v.y); put(v.z); put(v.w); }

void main() {
  TrilliumHaarNode n = nodes[u_node];
  for (int i = 0; i < 4; ++i) put(n.psi[i]);
  put(n.t_a);
  put(n.t_b);
  put(n.t_122);
  put(n.t_222);
  put(n.tree_node);
  put(n.child_span);
  for (int i = 0; i < 4; ++i) put(lookup[u_node].child[i]);
  put(info.level);
  put(info.wavelet_count);
  put(info.wavelet_root_span);
  put(info.tree_root_span);
  for (int r = 0; r < 20; ++r) {
    put(roots[r].centre_area);
    put(roots[r].inv_sqrt_area);
    put(roots[r].tree_node);
  }
  TrilliumSparseSetHeader h = trillium_sets[0].header;
  put(h.encoding);
  put(h.item_count);
  put(h.band_count);
  put(h.roots_base);
  put(h.scales_base);
  put(h.level);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) put(h.offsets_base[b]);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) put(h.nodes_base[b]);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) put(h.codes_base[b]);
  for (int b = 0; b < TRILLIUM_MAX_BANDS; ++b) put(h.dense_nodes[b]);
  put(trillium_sets[0].words[0]);
}
