// octahedral_map.glsl evaluated per query: q = (direction xyz, lod), p = (uv from the CPU,
// level, solid angle). Writes per query 4 vec4:
//   [0] (uv of the direction, 0, 0)   [1] (direction of p.uv, 0)
//   [2] bilinear(level, p.uv)        [3] trilinear(p.uv, lod)   [4] mean(direction, omega)
#version 450 core
layout(local_size_x = 64) in;

#include "gpu_layout.h"
#include "octahedral_map.glsl"

layout(binding = TRILLIUM_UNIT_ENVIRONMENT) uniform sampler2D u_env;
layout(std430, binding = 0) readonly buffer Queries { vec4 q[]; };
layout(std430, binding = 1) readonly buffer Params { vec4 p[]; };
layout(std430, binding = 2) writeonly buffer Out { vec4 results[]; };
uniform uint u_count;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= u_count) return;
  vec3 dir = q[i].xyz;
  float lod = q[i].w;
  vec2 uv = p[i].xy;
  int level = int(p[i].z);
  float omega = p[i].w;
  results[5u * i + 0u] = vec4(trillium_octa_uv(dir), 0.0, 0.0);
  results[5u * i + 1u] = vec4(trillium_octa_direction(uv), 0.0);
  results[5u * i + 2u] = vec4(trillium_octa_bilinear(u_env, level, uv), 0.0);
  results[5u * i + 3u] = vec4(trillium_octa_trilinear(u_env, uv, lod), 0.0);
  results[5u * i + 4u] = vec4(trillium_octa_mean(u_env, dir, omega), 0.0);
}
