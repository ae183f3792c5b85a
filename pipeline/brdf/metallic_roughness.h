// The glTF 2.0 metallic-roughness BRDF, in the form of the specification's Appendix B:
//
//   specular  = D(h) Vis(wo, wi)                 GGX, height-correlated Smith (pipeline/brdf/ggx.h)
//   F_s       = (1 - |wo.h|)^5                   Schlick's weight, h = normalize(wo + wi)
//   dielectric = fresnel_mix(ior 1.5, diffuse = b / pi, specular)
//              = (1 - F_d) b / pi + F_d specular,          F_d = 0.04 + 0.96 F_s
//   metal      = conductor_fresnel(f0 = b, specular) = (b + (1 - b) F_s) specular
//   f_r        = (1 - m) dielectric + m metal
//
// with b the linear base colour (RGB in [0, 1]), m the metallic factor in [0, 1] and
// alpha = roughness^2 (clamped, see ggx.h). Frame and contract: pipeline/brdf/brdf_sample.h.
//
// Energy: the metal and the specular part alone never reflect more than they receive. The
// specification's dielectric weights its diffuse term by 1 - F_d of the half vector of each
// direction pair, not by what the specular lobe actually took, so at grazing views its
// directional albedo exceeds 1 (a known property of the Appendix B form, measured in
// tests/pipeline/brdf/energy_test.cpp); this model reproduces the specification, not a fix of it.
//
// Sampling: a one-sample mixture of cosine-weighted hemisphere sampling (diffuse) and GGX
// visible-normal sampling (specular), the specular probability from the lobes' weights at the
// view (specular_probability()); pdf() is the mixture density.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"
#include "pipeline/brdf/ggx.h"

namespace trillium::brdf {

// Schlick's weight (1 - c)^5 for c = |wo.h| in [0, 1].
double schlick_weight(double cos_vh);
// The dielectric reflectance of glTF (ior 1.5, f0 = 0.04): 0.04 + 0.96 (1 - c)^5.
double dielectric_fresnel(double cos_vh);
inline constexpr double kDielectricF0 = 0.04;

class MetallicRoughness {
 public:
  MetallicRoughness(const glm::dvec3& base_color, double metallic, double roughness);

  glm::dvec3 eval(const glm::dvec3& wo, const glm::dvec3& wi) const;
  Sample sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;
  // Probability that sample() takes the specular (GGX) strategy at view wo.
  double specular_probability(const glm::dvec3& wo) const;

  const glm::dvec3& base_color() const { return base_color_; }
  double metallic() const { return metallic_; }
  double roughness() const { return roughness_; }
  const Ggx& ggx() const { return ggx_; }

 private:
  glm::dvec3 base_color_;
  double metallic_;
  double roughness_;
  Ggx ggx_;
};

}  // namespace trillium::brdf
