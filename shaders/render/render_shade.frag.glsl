// The shading pass as a fragment shader over a full-screen triangle (the same function as the
// compute pass); fragments of other atlases are discarded, keeping what earlier passes wrote.
#version 450 core

#include "render_shade.glsl"

layout(binding = TRILLIUM_RENDER_UNIT_IDS) uniform usampler2D u_id_texture;
uniform uint u_atlas;
layout(location = 0) out vec4 o_color;

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  uint id = texelFetch(u_id_texture, p, 0).x;
  if (trillium_sample_atlas(id) != u_atlas) discard;
  // The samples across and down (down the image: one GL row lower).
  bool across = uint(p.x) + 1u < frame.target.width;
  uvec2 next = uvec2(across ? texelFetch(u_id_texture, p + ivec2(1, 0), 0).x : 0u,
                     p.y > 0 ? texelFetch(u_id_texture, p - ivec2(0, 1), 0).x : 0u);
  o_color = trillium_shade_sample(id, uint(p.x), frame.target.height - 1u - uint(p.y), next);
}
