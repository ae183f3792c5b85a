#include "pipeline/brdf/phong.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/brdf/warp.h"

namespace trillium::brdf {

Phong::Phong(const glm::dvec3& kd, const glm::dvec3& ks, double exponent)
    : kd_(kd), ks_(ks), n_(std::max(0.0, exponent)) {
  const double d = std::max(0.0, channel_mean(kd_)), s = std::max(0.0, channel_mean(ks_));
  lobe_probability_ = d + s > 0.0 ? s / (d + s) : 0.0;
}

glm::dvec3 Phong::eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return glm::dvec3(0.0);
  const double c = std::max(0.0, glm::dot(reflect_z(wo), wi));
  return kd_ * kInvPi + ks_ * ((n_ + 2.0) / (2.0 * kPi) * std::pow(c, n_));
}

double Phong::lobe_pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  const double c = glm::dot(reflect_z(wo), wi);
  if (c <= 0.0) return 0.0;
  return (n_ + 1.0) / (2.0 * kPi) * std::pow(c, n_);
}

Sample Phong::sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  glm::dvec3 wi;
  if (u_lobe < lobe_probability_) {
    // cos alpha = u^(1/(n+1)) about r; 1 - cos alpha computed through expm1 so large
    // exponents keep the lobe's width.
    const double one_minus_c = -std::expm1(std::log(std::max(u.x, 1e-300)) / (n_ + 1.0));
    const double c = 1.0 - one_minus_c;
    const double s = std::sqrt(std::max(0.0, one_minus_c * (2.0 - one_minus_c)));
    const double phi = 2.0 * kPi * u.y;
    const auto frame = conventions::make_local_frame(reflect_z(wo), glm::dvec3(1.0, 0.0, 0.0));
    wi = glm::normalize(frame.to_world({s * std::cos(phi), s * std::sin(phi), c}));
  } else {
    wi = square_to_cosine_hemisphere(u);
  }
  return {wi, pdf(wo, wi)};
}

double Phong::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0) return 0.0;
  double p = (1.0 - lobe_probability_) * cosine_hemisphere_pdf(wi);
  if (lobe_probability_ > 0.0) p += lobe_probability_ * lobe_pdf(wo, wi);
  return p;
}

}  // namespace trillium::brdf
