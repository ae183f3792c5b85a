// The GGX / Trowbridge-Reitz microfacet distribution (isotropic) with height-correlated Smith
// masking-shadowing, and sampling of its distribution of visible normals (Heitz 2018, "Sampling
// the GGX Distribution of Visible Normals", JCGT 7(4)).
//
// Frame: local, +Z the macro-normal (pipeline/brdf/brdf_sample.h). alpha is the GGX width
// (glTF: alpha = roughness^2), clamped to [kMinAlpha, 1] so a roughness of 0 still has a
// finite density. Every function takes unit vectors.
//   D(h)        = alpha^2 / (pi ((h.x^2 + h.y^2) + alpha^2 h.z^2)^2)      for h.z > 0, else 0
//   Lambda(w)   = (sqrt(1 + alpha^2 tan^2 theta) - 1) / 2
//   G1(w)       = 1 / (1 + Lambda(w))
//   G2(wo, wi)  = 1 / (1 + Lambda(wo) + Lambda(wi))                         (height-correlated)
//   Vis(wo, wi) = G2 / (4 |wo.z| |wi.z|)
//               = 0.5 / (wi.z sqrt(wo.z^2 + alpha^2 s_o^2) + wo.z sqrt(wi.z^2 + alpha^2 s_i^2))
//                 with s^2 = x^2 + y^2: the glTF 2.0 specification's V_GGX.
// Visible-normal sampling draws h with density D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z and
// reflects wo about it; the density of wi = reflect(wo, h) over the sphere is
//   pdf(wi) = D_wo(h) / (4 wo.h) = G1(wo) D(h) / (4 wo.z),   h = normalize(wo + wi),
// which integrates to 1 over the sphere; the part below the horizon is the probability of a
// sample the BRDF gives zero.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"

namespace trillium::brdf {

inline constexpr double kMinAlpha = 1e-6;

// alpha = roughness^2 with the clamp above.
double alpha_from_roughness(double roughness);

struct Ggx {
  double alpha = 0.25;  // already clamped by the constructor
  explicit Ggx(double alpha_);

  double D(const glm::dvec3& h) const;
  double lambda(const glm::dvec3& w) const;
  double G1(const glm::dvec3& w) const;
  double G2(const glm::dvec3& wo, const glm::dvec3& wi) const;
  // D(h) Vis(wo, wi) with h = normalize(wo + wi): the specular BRDF without Fresnel.
  // Zero unless wo.z > 0 and wi.z > 0.
  double specular(const glm::dvec3& wo, const glm::dvec3& wi) const;
  double vis(const glm::dvec3& wo, const glm::dvec3& wi) const;

  // A visible normal for wo (wo.z > 0) from u in [0, 1)^2.
  glm::dvec3 sample_visible_normal(const glm::dvec3& wo, const glm::dvec2& u) const;
  // wi = reflect(wo, visible normal); see the header comment for the density.
  Sample sample(const glm::dvec3& wo, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;
};

// The half vector normalize(wo + wi); (0, 0, 1) in the degenerate wi = -wo case (density 0).
glm::dvec3 half_vector(const glm::dvec3& wo, const glm::dvec3& wi);

}  // namespace trillium::brdf
