// The energy-normalised modified Phong BRDF (Lewis 1994; Lafortune & Willems 1994):
//
//   f_r(wo, wi) = kd / pi + ks (n + 2) / (2 pi) max(0, r . wi)^n,   r = reflect(wo) about +Z
//
// kd, ks linear RGB, n >= 0 the exponent. r . wi = wo . reflect(wi), so f_r is reciprocal.
// The specular term's directional albedo is exactly ks at normal incidence and less at any
// other view, so kd + ks <= 1 per channel conserves energy. Frame and contract:
// pipeline/brdf/brdf_sample.h.
//
// Sampling: a one-sample mixture of cosine-weighted hemisphere sampling and the lobe density
// (n + 1) / (2 pi) cos^n(angle to r) over the sphere (directions below the horizon carry zero),
// the lobe chosen with probability mean(ks) / (mean(kd) + mean(ks)).
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"

namespace trillium::brdf {

class Phong {
 public:
  Phong(const glm::dvec3& kd, const glm::dvec3& ks, double exponent);

  glm::dvec3 eval(const glm::dvec3& wo, const glm::dvec3& wi) const;
  Sample sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;

  const glm::dvec3& kd() const { return kd_; }
  const glm::dvec3& ks() const { return ks_; }
  double exponent() const { return n_; }

 private:
  double lobe_pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;

  glm::dvec3 kd_, ks_;
  double n_;
  double lobe_probability_;
};

}  // namespace trillium::brdf
