#include "pipeline/brdf/mr_lobes.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "pipeline/brdf/metallic_roughness.h"
#include "pipeline/brdf/warp.h"

namespace trillium::brdf {

std::string_view mr_lobe_name(MrLobe lobe) {
  switch (lobe) {
    case MrLobe::kDiffuse:
      return "mr-diffuse";
    case MrLobe::kDielectricSpecular:
      return "mr-dielectric-specular";
    case MrLobe::kMetalSchlick:
      return "mr-metal-schlick";
    case MrLobe::kMetalBase:
      return "mr-metal-base";
  }
  return "?";
}

std::optional<MrLobe> parse_mr_lobe(std::string_view name) {
  for (MrLobe l : kMrLobes)
    if (mr_lobe_name(l) == name) return l;
  return std::nullopt;
}

std::array<glm::dvec3, kMrLobeCount> mr_lobe_weights(const glm::dvec3& b, double metallic) {
  const double m = std::clamp(metallic, 0.0, 1.0);
  return {(1.0 - m) * b, glm::dvec3(1.0 - m), glm::dvec3(m), m * b};
}

MrLobeBrdf::MrLobeBrdf(MrLobe lobe, double roughness)
    : lobe_(lobe), ggx_(alpha_from_roughness(roughness)) {}

double MrLobeBrdf::eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
  const glm::dvec3 h = half_vector(wo, wi);
  const double fs = schlick_weight(std::abs(glm::dot(wo, h)));
  switch (lobe_) {
    case MrLobe::kDiffuse:
      return (1.0 - dielectric_fresnel(std::abs(glm::dot(wo, h)))) * kInvPi;
    case MrLobe::kDielectricSpecular:
      return (kDielectricF0 + (1.0 - kDielectricF0) * fs) * ggx_.specular(wo, wi);
    case MrLobe::kMetalSchlick:
      return fs * ggx_.specular(wo, wi);
    case MrLobe::kMetalBase:
      return (1.0 - fs) * ggx_.specular(wo, wi);
  }
  return 0.0;
}

Sample MrLobeBrdf::sample(const glm::dvec3& wo, const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  if (lobe_ == MrLobe::kDiffuse) {
    const glm::dvec3 wi = square_to_cosine_hemisphere(u);
    return {wi, cosine_hemisphere_pdf(wi)};
  }
  return ggx_.sample(wo, u);
}

double MrLobeBrdf::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0) return 0.0;
  return lobe_ == MrLobe::kDiffuse ? cosine_hemisphere_pdf(wi) : ggx_.pdf(wo, wi);
}

UniformMrLobes::UniformMrLobes(double metallic, double roughness)
    : metallic_(std::clamp(metallic, 0.0, 1.0)),
      p1_(MrLobe::kDiffuse, roughness),
      p2_(MrLobe::kDielectricSpecular, roughness),
      p3_(MrLobe::kMetalSchlick, roughness),
      p4_(MrLobe::kMetalBase, roughness) {}

double UniformMrLobes::eval_colored(const glm::dvec3& wo, const glm::dvec3& wi) const {
  return (1.0 - metallic_) * p1_.eval(wo, wi) + metallic_ * p4_.eval(wo, wi);
}

double UniformMrLobes::eval_white(const glm::dvec3& wo, const glm::dvec3& wi) const {
  return (1.0 - metallic_) * p2_.eval(wo, wi) + metallic_ * p3_.eval(wo, wi);
}

glm::dvec3 UniformMrLobes::eval(const glm::dvec3& b, const glm::dvec3& wo,
                                const glm::dvec3& wi) const {
  return b * eval_colored(wo, wi) + glm::dvec3(eval_white(wo, wi));
}

double UniformMrLobes::colored_cosine_probability(const glm::dvec3& wo) const {
  // Approximate albedos of the two parts at the view: P1 ~ 1 - F_d, P4 ~ 1 - F_s.
  const double fs = schlick_weight(std::max(0.0, wo.z));
  const double wd = (1.0 - metallic_) * (1.0 - dielectric_fresnel(std::max(0.0, wo.z)));
  const double ws = metallic_ * (1.0 - fs);
  if (ws <= 0.0) return 1.0;
  return wd / (wd + ws);
}

Sample UniformMrLobes::sample_colored(const glm::dvec3& wo, double u_lobe,
                                      const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  const double pc = colored_cosine_probability(wo);
  const Sample s = u_lobe < pc ? p1_.sample(wo, u) : p4_.sample(wo, u);
  if (s.pdf <= 0.0) return {};
  return {s.wi, pdf_colored(wo, s.wi)};
}

double UniformMrLobes::pdf_colored(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0) return 0.0;
  const double pc = colored_cosine_probability(wo);
  double p = pc * p1_.pdf(wo, wi);
  if (pc < 1.0) p += (1.0 - pc) * p4_.pdf(wo, wi);
  return p;
}

Sample UniformMrLobes::sample_white(const glm::dvec3& wo, const glm::dvec2& u) const {
  return p2_.sample(wo, u);
}

double UniformMrLobes::pdf_white(const glm::dvec3& wo, const glm::dvec3& wi) const {
  return p2_.pdf(wo, wi);
}

}  // namespace trillium::brdf
