// basis_numbering.glsl evaluated for queries (D, node, d, c): writes subtree_size(D, d),
// child_id(D, node, d, c), contains(D, node, d, node + c * 7), node_depth(D, node).
#version 450 core
layout(local_size_x = 64) in;

#include "basis_numbering.glsl"

layout(std430, binding = 0) readonly buffer Queries { uvec4 queries[]; };
layout(std430, binding = 1) writeonly buffer Out { uvec4 results[]; };
uniform uint u_count;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= u_count) return;
  uvec4 q = queries[i];
  int D = int(q.x), d = int(q.z), c = int(q.w);
  uint node = q.y;
  results[i] = uvec4(trillium_subtree_size(D, d), trillium_child_id(D, node, d, c),
                     trillium_contains(D, node, d, node + uint(c) * 7u) ? 1u : 0u,
                     uint(trillium_node_depth(D, node)));
}
