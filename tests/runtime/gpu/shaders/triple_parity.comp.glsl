// One triple product per invocation: cases[i] = (V item, rho item, light index, -). The light
// buffer holds, per light, a mean pyramid (lookup form: one vec4 per node of the depth-L tree)
// or a dense coefficient vector (dense-light form: one vec4 per coefficient).
#version 450 core
layout(local_size_x = 32) in;

#include "gpu_layout.h"

layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE) readonly buffer Cases { uvec4 cases[]; };
layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE + 1) readonly buffer Light { vec4 light[]; };
layout(std430, binding = TRILLIUM_BINDING_FIRST_FREE + 2) writeonly buffer Results {
  vec4 results[];
};

uniform uint u_case_count;
uniform uint u_light_stride;

uint g_light_base = 0u;

#ifdef TRILLIUM_TRIPLE_LOOKUP
vec3 trillium_light_mean(uint tree_node, vec4 centre_area) {
  return light[g_light_base + tree_node].xyz;
}
#endif
#ifdef TRILLIUM_TRIPLE_DENSE_LIGHT
vec3 trillium_light_coeff(uint index) { return light[g_light_base + index].xyz; }
#endif

#include "triple_product.glsl"

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= u_case_count) return;
  uvec4 c = cases[i];
  g_light_base = c.z * u_light_stride;
#ifdef TRILLIUM_TRIPLE_LOOKUP
  results[i] = vec4(trillium_triple_sparse_lookup(c.x, c.y), 0.0);
#else
  results[i] = vec4(trillium_triple_sparse_dense_light(c.x, c.y), 0.0);
#endif
}
