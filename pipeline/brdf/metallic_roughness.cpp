#include "pipeline/brdf/metallic_roughness.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "pipeline/brdf/warp.h"

namespace trillium::brdf {

double schlick_weight(double cos_vh) {
  const double c = 1.0 - std::clamp(cos_vh, 0.0, 1.0);
  const double c2 = c * c;
  return c2 * c2 * c;
}

double dielectric_fresnel(double cos_vh) {
  return kDielectricF0 + (1.0 - kDielectricF0) * schlick_weight(cos_vh);
}

MetallicRoughness::MetallicRoughness(const glm::dvec3& base_color, double metallic,
                                     double roughness)
    : base_color_(base_color),
      metallic_(std::clamp(metallic, 0.0, 1.0)),
      roughness_(roughness),
      ggx_(alpha_from_roughness(roughness)) {}

glm::dvec3 MetallicRoughness::eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return glm::dvec3(0.0);
  const glm::dvec3 h = half_vector(wo, wi);
  const double fs = schlick_weight(std::abs(glm::dot(wo, h)));
  const double fd = kDielectricF0 + (1.0 - kDielectricF0) * fs;
  const double spec = ggx_.specular(wo, wi);
  const double m = metallic_;
  const glm::dvec3 dielectric = (1.0 - fd) * base_color_ * kInvPi + glm::dvec3(fd * spec);
  const glm::dvec3 metal = (base_color_ + (glm::dvec3(1.0) - base_color_) * fs) * spec;
  return (1.0 - m) * dielectric + m * metal;
}

double MetallicRoughness::specular_probability(const glm::dvec3& wo) const {
  // The weight each lobe has at the view, with the Fresnel of the view angle standing in for
  // that of the (unknown) half vector: proportional to what each strategy must carry.
  const double m = metallic_;
  const double b = std::max(0.0, channel_mean(base_color_));
  const double fs = schlick_weight(std::max(0.0, wo.z));
  const double fd = kDielectricF0 + (1.0 - kDielectricF0) * fs;
  const double w_diffuse = (1.0 - m) * b * (1.0 - fd);
  const double w_specular = (1.0 - m) * fd + m * (b + (1.0 - b) * fs);
  if (w_diffuse <= 0.0) return 1.0;
  return w_specular / (w_specular + w_diffuse);
}

Sample MetallicRoughness::sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  const double ps = specular_probability(wo);
  glm::dvec3 wi;
  if (u_lobe < ps) {
    const Sample s = ggx_.sample(wo, u);
    if (s.pdf <= 0.0) return {};
    wi = s.wi;
  } else {
    wi = square_to_cosine_hemisphere(u);
  }
  return {wi, pdf(wo, wi)};
}

double MetallicRoughness::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0) return 0.0;
  const double ps = specular_probability(wo);
  double p = ps * ggx_.pdf(wo, wi);
  if (ps < 1.0) p += (1.0 - ps) * cosine_hemisphere_pdf(wi);
  return p;
}

}  // namespace trillium::brdf
