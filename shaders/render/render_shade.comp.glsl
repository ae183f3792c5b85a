// The shading pass as a compute shader: one invocation per target sample, 8 x 8 tiles; shades
// the samples of atlas u_atlas (one dispatch per visibility texture, each with its V set bound).
#version 450 core
layout(local_size_x = 8, local_size_y = 8) in;

#include "render_shade.glsl"

layout(r32ui, binding = TRILLIUM_RENDER_IMAGE_IDS) uniform readonly restrict uimage2D u_ids;
layout(rgba32f, binding = TRILLIUM_RENDER_IMAGE_SHADED) uniform writeonly restrict image2D u_shaded;
uniform uint u_atlas;

void main() {
  uvec2 p = gl_GlobalInvocationID.xy;
  if (p.x >= frame.target.width || p.y >= frame.target.height) return;
  uint id = imageLoad(u_ids, ivec2(p)).x;
  if (trillium_sample_atlas(id) != u_atlas) return;
  // The samples across and down (down the image: one GL row lower).
  ivec2 q = ivec2(p);
  uvec2 next = uvec2(p.x + 1u < frame.target.width ? imageLoad(u_ids, q + ivec2(1, 0)).x : 0u,
                     p.y > 0u ? imageLoad(u_ids, q - ivec2(0, 1)).x : 0u);
  imageStore(u_shaded, ivec2(p),
             trillium_shade_sample(id, p.x, frame.target.height - 1u - p.y, next));
}
