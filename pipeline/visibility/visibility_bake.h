// Visibility of a surface point in its local frame, as leaf means at one basis level.
//
// For a surface sample (point p, geometric normal n_g, local frame from the shading normal and the
// frame tangent, format/conventions/local_frame.h), three regions of directions d (local z along
// the shading normal):
//   filled   z <= 0: below the shading horizon, where rho (cosine-weighted) is 0, so V's value
//            there never reaches B; V = 1, which costs no coefficients (kOneBelowShadingHorizon,
//            the default). With kZero this region is traced like the others (V = 0 below n_g).
//   wedge    z > 0 and d . n_g <= 0: the sliver between the shading and geometric planes, from
//            inside the surface: V = 0.
//   traced   the rest: the visibility of real rays.
// The mean of V on leaf t of the level is
//   V_t = a_t^fill / a_t + (a_t^traced / a_t) * sum_{k traced} w_k vis(d_k) / sum_{k traced} w_k
// with exact areas of the leaf's parts (the spherical triangle clipped by the great circles),
// d_k = frame.to_world(quadrature direction k of the leaf) (leaf_quadrature.h) and vis(d) = 1
// when the ray from the robustly offset origin (pipeline/raytrace/ray_offset.h) hits nothing. So
// an unoccluded sample's V is 1 everywhere with the fill (the hemisphere indicator without), a
// function with no wavelet detail, whatever the ray count: the per-texel budget goes to
// occluders, not to the horizon's great circle. Leaves in the filled or wedge region cost no
// rays, and a traced sliver that no quadrature point reaches gets one ray through its centre.
// Rays go to Embree as streams of up to 1024 coherent rays (one origin).
#pragma once

#include <cstdint>
#include <span>

#include <glm/vec3.hpp>

#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/visibility/leaf_quadrature.h"
#include "pipeline/visibility/visibility_fill.h"

namespace trillium::pipeline {

struct SurfaceSample {
  glm::vec3 position{0.0f};
  glm::vec3 geometric_normal{0.0f, 0.0f, 1.0f};  // unit, the side the sample sees from
  glm::vec3 shading_normal{0.0f, 0.0f, 1.0f};    // unit; the local frame's +Z
  glm::vec3 frame_tangent{1.0f, 0.0f, 0.0f};     // the local frame's tangent reference
};

struct VisibilityCounters {
  uint64_t rays = 0;           // rays traced
  uint64_t blocked = 0;        // of which hit something
  uint64_t leaves_culled = 0;  // leaves that cost no rays (filled or wedge)
};

// Leaf means (level of `quadrature`, by leaf index) of one sample's visibility. Thread-safe.
void bake_visibility(const EmbreeScene& scene, const LeafQuadrature& quadrature,
                     const SurfaceSample& sample, std::span<float> leaf_means,
                     VisibilityCounters* counters,
                     VisibilityFill fill = VisibilityFill::kOneBelowShadingHorizon);

// The rays bake_visibility would trace for a sample, without tracing them (for the benchmark that
// compares the bake's throughput with raw Embree on the same rays).
void generate_visibility_rays(const LeafQuadrature& quadrature, const SurfaceSample& sample,
                              std::vector<RTCRay>& rays,
                              VisibilityFill fill = VisibilityFill::kOneBelowShadingHorizon);

}  // namespace trillium::pipeline
