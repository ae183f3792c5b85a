// The surface a sample sees and the texels and lobe slices it blends, on the CPU: the same
// functions as shaders/render/render_surface.glsl, with the same float operations in the same
// order (shading_kernel.h gives the contract of a sample).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "runtime/cpu/kernel_data.h"

namespace trillium::cpu {

// The surface seen by one sample.
struct SurfaceSample {
  uint32_t primitive = 0, material = 0, atlas = 0;
  glm::vec3 t{1, 0, 0}, b{0, 1, 0}, n{0, 0, 1};  // local frame (after the normal map)
  glm::vec3 view{0, 0, 1};                       // direction to the camera, local coordinates
  glm::vec2 atlas_uv{0.0f};
  // The material's texcoords (TEXCOORD_0) and their change to the next sample across and down
  // (du/dx, dv/dx, du/dy, dv/dy), which sizes a weight texture's filter (uv0_gradient).
  glm::vec2 uv0{0.0f};
  glm::vec4 uv0_gradient{0.0f};
  glm::mat3 rotation{1.0f};  // local -> map frame: R_y(phi) (t, b, n)
  // Where a normal map turned the frame: V's own frame (the interpolated normal's, the one the
  // bake traced V in) and the view whose sliced lobe peaks, in that frame, where the turned
  // lobe does (visibility_view). The occlusion form's triple product meets V there, so that an
  // occluder's reflection lands where the geometry puts it (triple_kernel.cpp).
  bool normal_mapped = false;
  glm::mat3 visibility_rotation{1.0f};  // V's frame -> map frame
  glm::vec3 visibility_view{0, 0, 1};
  // V's normal in the local frame: no light arrives from below its plane (the surface itself
  // is there), which the turned lobe's exact side must not count either.
  glm::vec3 visibility_normal{0, 0, 1};
  // The normal map (TRILLIUM_RENDER_NONE: none), its tangent basis (T_g, B_g, N) and V's frame
  // (T, B, N before the map), world; and the sample's ray (footprint_frames reads the map again).
  uint32_t normal_map = TRILLIUM_RENDER_NONE;
  glm::mat3 tangents{1.0f}, visibility_frame{1.0f};
  glm::vec3 dir{0.0f};
  // How the interpolated normal spreads over the sample's footprint, as a covariance of slopes
  // (xx, xy, yy) in (t, b) (footprint_covariance): what the analytic lobes widen by.
  glm::vec3 footprint{0.0f};
};

struct TexelBlend {
  int count = 0;
  uint32_t item[TRILLIUM_MAX_TEXELS] = {};
  float weight[TRILLIUM_MAX_TEXELS] = {};
};

struct RhoBlend {
  int count = 0;
  uint32_t item[TRILLIUM_MAX_RHO_STREAMS] = {};
  glm::vec3 weight[TRILLIUM_MAX_RHO_STREAMS] = {};
  // The occlusion form's exact side (glossy.h): the blend's Lambert lobes' summed weight, and
  // its other lobes with their weights; `analytic` when every lobe is Lambert or has an
  // analytic form (render_layout.h lobe model records).
  bool analytic = true;
  glm::vec3 lambert_weight{0.0f};
  int glossy = 0;
  uint32_t glossy_lobe[TRILLIUM_MAX_RHO_STREAMS] = {};
  glm::vec3 glossy_weight[TRILLIUM_MAX_RHO_STREAMS] = {};
};

// The unit ray through continuous image point (px, py) (output pixels, y down).
glm::vec3 camera_ray(const gpu::RenderFrame& f, float px, float py);
// (w0, w1, w2) of the ray's hit on the triangle's plane, clamped to the triangle.
glm::vec3 hit_barycentrics(const KernelData& k, uint32_t triangle, const glm::vec3& origin,
                           const glm::vec3& dir);
SurfaceSample surface_sample(const KernelData& k, uint32_t triangle, const glm::vec3& dir);
// The rotations (local -> map frame, at frame f) of the flat surfaces: primitives whose vertices
// all have one normal and one frame tangent, so that surface_sample gives every texel of them
// that one frame (a floor). Each distinct rotation once, in primitive order: the lookup mode's
// shared lights (light_tree.h pack_shared_lights).
std::vector<glm::mat3> flat_surface_rotations(const gpu::RenderFrame& f,
                                              std::span<const gpu::RenderVertex> vertices,
                                              std::span<const glm::uvec4> triangles);
// How the interpolated normal spreads over a target sample's footprint. The sample's ray (dir)
// and the next samples' rays across (dx) and down (dy) meet the triangle's plane, where the
// vertex normals interpolate (unclamped: a GPU derivative's view) to N, N_x and N_y. Their
// differences' slopes in tbn's (t, b) span a box filter's footprint, whose covariance is
// (e_x e_x^T + e_y e_y^T) / 12, returned as (xx, xy, yy), its trace capped at
// TRILLIUM_MAX_NORMAL_VARIANCE. A GGX lobe whose slope covariance alpha^2 I grows by it stands
// for its footprint's mean rather than one point of it (specular antialiasing, after Kaplanyan et
// al. 2016): across one sample of a 256^2 bunny the normal turns further than a roughness-0.1
// lobe is wide, and 2 x 2 samples otherwise alias its highlights (docs/glossy.md).
// The extrapolation cannot see a crease between triangles, so where the next sample across or
// down (next_ids: its id, triangle + 1, 0 for none) lies on another triangle of the same
// primitive, that triangle's own normal at its own hit gives a second estimate, and the
// covariance with the larger trace is returned: each estimate can only miss spread.
glm::vec3 footprint_covariance(const KernelData& k, uint32_t triangle, const glm::mat3& tbn,
                               const glm::vec3& dir, const glm::vec3& dx, const glm::vec3& dy,
                               const glm::uvec2& next_ids);
// The material's texcoords at the next samples' rays across (dx) and down (dy) on the
// triangle's plane, less the sample's own: the footprint a weight texture over the material's
// texcoords is filtered over. 0 where a ray runs along the plane.
glm::vec4 uv0_gradient(const KernelData& k, uint32_t triangle, const glm::vec2& uv0,
                       const glm::vec3& dx, const glm::vec3& dy);
// Where a sample reads a weight texture, for every lobe at once: lobe q's texel at offset o is
// word base + q * lobe_stride + o. Over the atlas, `texels` texels (the visibility's texel or
// bilinear blend) with weights; over the material's texcoords, `taps` trilinear taps, each a
// bilinear read of level l0 weighted 1 - t and, where t > 0, of level l1 weighted t.
struct WeightBilinear {
  uint32_t base = 0, lobe_stride = 0;
  uint32_t row[2] = {0u, 0u}, column[2] = {0u, 0u};  // word offsets of rows j0, j1, columns i0, i1
  float fx = 0.0f, fy = 0.0f;
};

struct WeightFootprint {
  bool material = false;
  int texels = 0;  // over the atlas
  uint32_t base = 0, lobe_stride = 0;
  uint32_t texel[4] = {};
  float texel_weight[4] = {};
  int taps = 0;  // over the material's texcoords
  float t = 0.0f;
  WeightBilinear level[TRILLIUM_WEIGHT_TAPS][2];
};

// Weight texture `texture`'s footprint for sample s, computed once per sample: over the atlas,
// the texel (or bilinear blend) the visibility uses; over the material's texcoords, the mean over
// the sample's footprint (s.uv0_gradient), trilinear taps with wrapping along its longer side at
// the mip level of its shorter (runtime/scene/weight_texture.h, TRILLIUM_WEIGHT_TAPS).
WeightFootprint weight_footprint(const KernelData& k, uint32_t texture, const SurfaceSample& s);
// Lobe `lobe`'s weight read through the footprint.
glm::vec3 weight_value(const KernelData& k, const WeightFootprint& f, uint32_t lobe);
TexelBlend texel_blend(const KernelData& k, const SurfaceSample& s);

// A normal-mapped sample's footprint as the normal map sees it: where the footprint's longer
// side (s.uv0_gradient) spans TRILLIUM_NORMAL_FOOTPRINT_TEXELS texels of the map or more, up to
// TRILLIUM_NORMAL_FOOTPRINT_FRAMES frames turned by the map at evenly spaced points along it, each
// with its rotation, view and V's normal (SurfaceSample's meanings). What the sample's lobes
// receive unoccluded is their mean, a frame turned away from the camera adding nothing
// (triple_kernel.cpp): a far floor's pixel spans many bumps, some hidden, and the mean of their
// responses is not the response of their mean normal. count 0: the sample's own frame alone.
struct FootprintFrames {
  int count = 0;
  glm::mat3 rotation[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
  glm::vec3 view[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
  glm::vec3 horizon[TRILLIUM_NORMAL_FOOTPRINT_FRAMES];
};
FootprintFrames footprint_frames(const KernelData& k, const SurfaceSample& s);
RhoBlend rho_blend(const KernelData& k, const SurfaceSample& s);
// The same lobes and weights with their slices read at `slice_view` and their energy still at
// the sample's view (the normal-mapped occlusion form's blend, in V's frame).
RhoBlend rho_blend(const KernelData& k, const SurfaceSample& s, const glm::vec3& slice_view);

}  // namespace trillium::cpu
