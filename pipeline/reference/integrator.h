// The direct-lighting estimator of the reference renderer: the integral PRT computes,
//   L_o(x, wo) = int L(wi) V(x, wi) f_r(wo, wi) max(0, n_s . wi) d wi,
// with L the distant lighting (lighting.h), V visibility by real rays, f_r the material's BRDF
// (pipeline/brdf) in the shading frame of surface.h, no interreflection and no emission.
//
// One sample = one light sample + one BRDF sample, combined by multiple importance sampling
// with the power heuristic (Veach 1997). Rules:
//   - wi below the geometric tangent plane (n_g . wi <= 0) is blocked (V = 0), whatever the
//     shading normal says; a view below the shading hemisphere (wo . n_s <= 0) reflects nothing
//     (the BRDFs are zero there).
//   - shadow rays start at x + eps n_g (n_g on the side wi leaves from), with
//       eps = kOffsetRelative * M + kOffsetExtent * extent,
//     M the largest coordinate magnitude of x and of the hit triangle's vertices (Embree's float
//     rounding of the ray and of the triangle grows with them), extent the scene's bounding-box
//     diagonal. The offset is along n_g only, so it never crosses a thin wall more than eps thick.
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/import/scene_import.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/sampler.h"
#include "pipeline/reference/surface.h"

namespace trillium::reference {

inline constexpr double kOffsetRelative = 4e-6;  // about 32 float ulps of M
inline constexpr double kOffsetExtent = 1e-9;

class DirectLighting {
 public:
  // All three must outlive the integrator.
  DirectLighting(const pipeline::LoadedScene& scene, const pipeline::EmbreeScene& tracer,
                 const Lighting& lighting);

  struct Result {
    glm::dvec3 radiance{0.0};
    bool hit = false;  // the ray hit geometry (else radiance is the lighting seen)
  };
  // One sample of the radiance arriving along the ray (origin, unit direction), towards origin,
  // from the uniforms u (u.pixel is not used: the caller placed the ray).
  Result trace(const glm::dvec3& origin, const glm::dvec3& direction, const ShadeSample& u) const;
  // One sample of the radiance leaving a surface point towards wo (world, unit).
  glm::dvec3 shade(const SurfacePoint& sp, const pipeline::Hit& hit, const glm::dvec3& wo,
                   const ShadeSample& u) const;
  // The shadow-ray offset at a hit (see the header comment).
  double ray_offset(const glm::dvec3& position, const pipeline::Hit& hit) const;

 private:
  const pipeline::LoadedScene& scene_;
  const pipeline::EmbreeScene& tracer_;
  const Lighting& lighting_;
};

}  // namespace trillium::reference
