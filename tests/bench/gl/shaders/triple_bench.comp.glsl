// Benchmark kernel: invocation i evaluates B for V item i % u_v_items and rho item 0, with the
// lighting from (BENCH_LIGHT_PYRAMID) a mean pyramid buffer, (BENCH_LIGHT_OCTAHEDRAL) the
// prefiltered octahedral map at each child's centre and solid angle (the per-pixel lookup
// strategy), or (dense-light form) a dense coefficient buffer.
#version 450 core
layout(local_size_x = 64) in;

#include "gpu_layout.h"

layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE) readonly buffer Light { vec4 light[]; };
layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE + 1) writeonly buffer Results {
  vec4 results[];
};
uniform uint u_count;
uniform uint u_v_items;

#if defined(BENCH_LIGHT_OCTAHEDRAL)
#include "octahedral_map.glsl"
layout(binding = TRILLIUM_UNIT_ENVIRONMENT) uniform sampler2D u_env;
vec3 trillium_light_mean(uint tree_node, vec4 centre_area) {
  return trillium_octa_mean(u_env, centre_area.xyz, centre_area.w);
}
#elif defined(BENCH_LIGHT_PYRAMID)
vec3 trillium_light_mean(uint tree_node, vec4 centre_area) { return light[tree_node].xyz; }
#else
vec3 trillium_light_coeff(uint index) { return light[index].xyz; }
#endif

#include "triple_product.glsl"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= u_count) return;
#ifdef TRILLIUM_TRIPLE_LOOKUP
  results[i] = vec4(trillium_triple_sparse_lookup(i % u_v_items, 0u), 0.0);
#else
  results[i] = vec4(trillium_triple_sparse_dense_light(i % u_v_items, 0u), 0.0);
#endif
}
