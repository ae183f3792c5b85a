// One sample of the N x N-supersampled target (runtime/cpu/shading_kernel.cpp shade_sample):
// id = triangle + 1 from the id pass (0: background). (x, y_down): the sample, y down; next_ids:
// the ids of the samples across (x + 1) and down (y_down + 1), 0 outside the target.
#ifndef TRILLIUM_RENDER_SHADE_GLSL
#define TRILLIUM_RENDER_SHADE_GLSL

#include "render_triple.glsl"

vec4 trillium_shade_sample(uint id, uint x, uint y_down, uvec2 next_ids) {
  float n = float(frame.target.ssaa);
  vec3 dir = trillium_camera_ray((float(x) + 0.5) / n, (float(y_down) + 0.5) / n);
  if (id == 0u) {
    if (frame.mode.background == 0u) return vec4(0.0);
    vec3 m = frame.env_rotation0.xyz * dir.x + frame.env_rotation1.xyz * dir.y +
             frame.env_rotation2.xyz * dir.z;
    vec2 uv = trillium_octa_uv(m);
    int size = textureSize(u_environment, 0).x;
    int i = clamp(int(uv.x * float(size)), 0, size - 1);
    int j = clamp(int(uv.y * float(size)), 0, size - 1);
    return vec4(texelFetch(u_environment, ivec2(i, j), 0).rgb * frame.light.y, 0.0);
  }
  TrilliumSurface s = trillium_surface(id - 1u, dir);
  vec3 dx = trillium_camera_ray((float(x) + 1.5) / n, (float(y_down) + 0.5) / n);
  vec3 dy = trillium_camera_ray((float(x) + 0.5) / n, (float(y_down) + 1.5) / n);
  // A weight texture over the material's texcoords is filtered over the sample's footprint, and
  // a minified normal map averaged over it (trillium_footprint_frames).
  uint weights =
      trillium_material_record(records[frame.records_a.materials + s.material]).weight_texture;
  if (s.normal_mapped ||
      (weights != TRILLIUM_RENDER_NONE &&
       trillium_weight_levels_record(records[frame.records_b.weight_textures + 2u * weights + 1u])
               .material_coordinates != 0u))
    s.uv0_gradient = trillium_uv0_gradient(id - 1u, s.uv0, dx, dy);
  TrilliumTexels tx = trillium_texel_blend(s);
  TrilliumRho rb = trillium_rho_blend(s);
#if TRILLIUM_RENDER_MODE == TRILLIUM_MODE_PAPER
  vec3 b = trillium_shade_paper(s, tx, rb);
#else
  // Only the analytic glossy lobes read the footprint (shading_kernel.cpp shade_sample).
  if (rb.glossy > 0)
    s.footprint = trillium_footprint(id - 1u, mat3(s.t, s.b, s.n), dir, dx, dy, next_ids);
  vec3 b = trillium_shade_wavelet(s, tx, rb);
#endif
  return vec4(b * frame.light.x, 1.0);
}

// The atlas whose pass shades a sample (the background goes with atlas 0).
uint trillium_sample_atlas(uint id) {
  if (id == 0u) return 0u;
  uint primitive = triangles[id - 1u].w;
  return trillium_primitive_record(records[frame.records_a.primitives + primitive]).atlas;
}

#endif  // TRILLIUM_RENDER_SHADE_GLSL
