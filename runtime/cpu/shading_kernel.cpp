// Mirrors shaders/render/render_shade.glsl: keep the two in step (same operations, same order).
#include "runtime/cpu/shading_kernel.h"

#include <algorithm>

#include "format/conventions/octahedral_map.h"

namespace trillium::cpu {

using glm::vec2;
using glm::vec3;
using glm::vec4;

glm::vec4 shade_sample(const KernelData& k, uint32_t id, uint32_t x, uint32_t y_down,
                       const glm::uvec2& next_ids) {
  const gpu::RenderFrame& f = *k.frame;
  const float n = float(f.target.ssaa);
  const vec3 dir = camera_ray(f, (float(x) + 0.5f) / n, (float(y_down) + 0.5f) / n);
  if (id == 0u) {
    if (f.mode.background == 0u || !k.environment) return vec4(0.0f);
    const vec3 r0 = vec3(f.env_rotation0), r1 = vec3(f.env_rotation1), r2 = vec3(f.env_rotation2);
    const vec3 m = r0 * dir.x + r1 * dir.y + r2 * dir.z;
    const vec2 uv = conventions::octahedral_uv(m);
    const int size = k.environment->size(0);
    const int i = std::clamp(int(uv.x * float(size)), 0, size - 1);
    const int j = std::clamp(int(uv.y * float(size)), 0, size - 1);
    return vec4(k.environment->level(0)[size_t(j) * size_t(size) + size_t(i)] * f.light.y, 0.0f);
  }
  SurfaceSample s = surface_sample(k, id - 1u, dir);
  const vec3 dx = camera_ray(f, (float(x) + 1.5f) / n, (float(y_down) + 0.5f) / n);
  const vec3 dy = camera_ray(f, (float(x) + 0.5f) / n, (float(y_down) + 1.5f) / n);
  // A weight texture over the material's texcoords is filtered over the sample's footprint, and
  // a minified normal map averaged over it (footprint_frames).
  const uint32_t weights =
      gpu::trillium_material_record(k.records[f.records_a.materials + s.material]).weight_texture;
  if (s.normal_mapped || (weights != TRILLIUM_RENDER_NONE &&
                          gpu::trillium_weight_levels_record(
                              k.records[f.records_b.weight_textures + 2u * weights + 1u])
                                  .material_coordinates != 0u))
    s.uv0_gradient = uv0_gradient(k, id - 1u, s.uv0, dx, dy);
  const TexelBlend tx = texel_blend(k, s);
  const RhoBlend rb = rho_blend(k, s);
  // Only the wavelet modes' analytic glossy lobes read the footprint: three plane solves a
  // sample, so the paper mode and Lambert-only samples skip them.
  if (f.mode.shading != TRILLIUM_MODE_PAPER && rb.glossy > 0)
    s.footprint = footprint_covariance(k, id - 1u, glm::mat3(s.t, s.b, s.n), dir, dx, dy, next_ids);
  const vec3 b = f.mode.shading == TRILLIUM_MODE_PAPER ? shade_paper(k, s, tx, rb)
                                                       : shade_wavelet(k, s, tx, rb);
  return vec4(b * f.light.x, 1.0f);
}

}  // namespace trillium::cpu
