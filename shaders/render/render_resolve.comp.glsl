// The N x N box filter of --ssaa: each output pixel the mean of its N x N samples (RGB and
// coverage), summed row by row (runtime/cpu/evaluator.cpp resolves in the same order).
#version 450 core
layout(local_size_x = 8, local_size_y = 8) in;

#include "render_layout.h"

layout(std140, binding = TRILLIUM_RENDER_UBO_FRAME) uniform TrilliumRenderFrame { RenderFrame frame; };
layout(rgba32f, binding = TRILLIUM_RENDER_IMAGE_SHADED) uniform readonly restrict image2D u_shaded;
layout(rgba32f, binding = TRILLIUM_RENDER_IMAGE_RESOLVED) uniform writeonly restrict image2D u_resolved;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  uint w = uint(frame.image.z), h = uint(frame.image.w);
  if (p.x >= w || p.y >= h) return;
  uint n = frame.target.ssaa;
  vec4 sum = vec4(0.0);
  for (uint b = 0u; b < n; ++b) {
    for (uint a = 0u; a < n; ++a) sum = sum + imageLoad(u_shaded, ivec2(p * n + uvec2(a, b)));
  }
  imageStore(u_resolved, ivec2(p), sum / float(n * n));
}
