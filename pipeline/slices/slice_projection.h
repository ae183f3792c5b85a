// Projection of one BRDF lobe slice rho(w) = P(w_o, w) max(cos theta, 0) (local frame) onto the
// leaf means of a basis level, accurate for lobes from Lambert to mirror-like GGX.
//
// Quadrature: two deterministic estimators of each leaf's integral, combined per point by the
// power heuristic of multiple importance sampling:
//   Q  every leaf's m x m stratified points (format/basis/projection.h); a deterministic O(h^2)
//      rule, as accurate on smooth integrands as ~m^4 random points, so weighted as density
//      m^4 / a_t
//   B  N = s x s importance samples of the lobe (its own sampler, stratum centres of the unit
//      square, lobe choice from a third van der Corput coordinate), density N pdf(w), each
//      located in its leaf
// so smooth lobes are integrated by Q (error O(1/m^2) per leaf), sharp ones by B (whose samples
// all land near the peak), and every leaf integral is consistent. The slice's energy
// sum_t a_t mean_t is its directional albedo (tested to 1% at roughness 0.02).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "pipeline/slices/lobe_model.h"

namespace trillium::pipeline {

struct SliceQuadrature {
  int points_per_side = 8;     // m
  int samples_per_side = 512;  // s (N = s^2 importance samples)
};

// Leaf means (by leaf index) of the slice at view wo (unit, wo.z > 0) at `level`.
std::vector<double> project_slice(const LobeModel& lobe, const glm::dvec3& wo, int level,
                                  const SliceQuadrature& q = {});

// Directional albedo integral of P(wo, w) cos over the hemisphere by importance sampling with
// n x n strata (the yardstick for the energy tests and reports).
double directional_albedo(const LobeModel& lobe, const glm::dvec3& wo, int n = 1024);

// The albedo samples an archive's view-dependent lobe carries (format 1.2, brdfLobe.albedo):
// directional_albedo at the m angles of conventions::albedo_sample_angle_deg, with n x n strata
// each (the default n = 256 is within 6e-4 of 2048^2 strata for the metallic-roughness lobes at
// roughness 0.01 to 1: 3e-5 for sharp lobes, the worst at roughness 0.3; tested to 1e-3).
inline constexpr uint32_t kAlbedoSamples = 91;  // one per degree
double albedo_sample(const LobeModel& lobe, uint32_t k, uint32_t m = kAlbedoSamples, int n = 256);

}  // namespace trillium::pipeline
