// Lambertian reflection: f_r = albedo / pi, sampled cosine-weighted.
// Frame and contract: pipeline/brdf/brdf_sample.h. Albedo is linear RGB; an albedo of 1 reflects
// all incident energy (directional albedo exactly 1 at every view).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"

namespace trillium::brdf {

struct Lambert {
  glm::dvec3 albedo{0.8};

  glm::dvec3 eval(const glm::dvec3& wo, const glm::dvec3& wi) const;
  Sample sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;
};

}  // namespace trillium::brdf
