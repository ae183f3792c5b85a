#include "pipeline/brdf/ggx.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace trillium::brdf {

double alpha_from_roughness(double roughness) {
  return std::clamp(roughness * roughness, kMinAlpha, 1.0);
}

Ggx::Ggx(double alpha_) : alpha(std::clamp(alpha_, kMinAlpha, 1.0)) {}

glm::dvec3 half_vector(const glm::dvec3& wo, const glm::dvec3& wi) {
  const glm::dvec3 s = wo + wi;
  const double len = glm::length(s);
  // wo.h = (1 + wo.wi) / len is then >= 0, so visible normals and reflection agree.
  return len > 0.0 ? s / len : glm::dvec3(0.0, 0.0, 1.0);
}

double Ggx::D(const glm::dvec3& h) const {
  if (h.z <= 0.0) return 0.0;
  // sin^2 + alpha^2 cos^2 written on the components: no cancellation near the peak, where
  // cos^2 (alpha^2 - 1) + 1 would lose everything for small alpha.
  const double a2 = alpha * alpha;
  const double k = (h.x * h.x + h.y * h.y) + a2 * h.z * h.z;
  return a2 / (kPi * k * k);
}

double Ggx::lambda(const glm::dvec3& w) const {
  const double z2 = w.z * w.z;
  const double s2 = w.x * w.x + w.y * w.y;
  if (z2 == 0.0) return s2 > 0.0 ? INFINITY : 0.0;
  // (sqrt(1 + a^2 tan^2) - 1) / 2 = (a^2 tan^2 / 2) / (sqrt(1 + a^2 tan^2) + 1): no cancellation.
  const double t = alpha * alpha * s2 / z2;
  return 0.5 * t / (std::sqrt(1.0 + t) + 1.0);
}

double Ggx::G1(const glm::dvec3& w) const {
  return w.z > 0.0 ? 1.0 / (1.0 + lambda(w)) : 0.0;
}

double Ggx::G2(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
  return 1.0 / (1.0 + lambda(wo) + lambda(wi));
}

double Ggx::vis(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
  const double a2 = alpha * alpha;
  const double so2 = wo.x * wo.x + wo.y * wo.y, si2 = wi.x * wi.x + wi.y * wi.y;
  const double go = std::sqrt(wo.z * wo.z + a2 * so2);
  const double gi = std::sqrt(wi.z * wi.z + a2 * si2);
  return 0.5 / (wi.z * go + wo.z * gi);
}

double Ggx::specular(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return 0.0;
  return D(half_vector(wo, wi)) * vis(wo, wi);
}

glm::dvec3 Ggx::sample_visible_normal(const glm::dvec3& wo, const glm::dvec2& u) const {
  // Stretch to the hemisphere configuration (alpha = 1), sample the projected hemisphere seen
  // from the stretched view, unstretch.
  const glm::dvec3 v = glm::normalize(glm::dvec3(alpha * wo.x, alpha * wo.y, wo.z));
  const double len2 = v.x * v.x + v.y * v.y;
  const glm::dvec3 t1 =
      len2 > 0.0 ? glm::dvec3(-v.y, v.x, 0.0) / std::sqrt(len2) : glm::dvec3(1.0, 0.0, 0.0);
  const glm::dvec3 t2 = glm::cross(v, t1);
  const double r = std::sqrt(u.x);
  const double phi = 2.0 * kPi * u.y;
  const double p1 = r * std::cos(phi);
  double p2 = r * std::sin(phi);
  // Warp the disk so its lower half covers the part of the projected hemisphere that faces v.
  const double s = 0.5 * (1.0 + v.z);
  p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * p2;
  const glm::dvec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * v;
  return glm::normalize(glm::dvec3(alpha * nh.x, alpha * nh.y, std::max(0.0, nh.z)));
}

Sample Ggx::sample(const glm::dvec3& wo, const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  const glm::dvec3 h = sample_visible_normal(wo, u);
  const double woh = glm::dot(wo, h);
  if (!(woh > 0.0)) return {};
  const glm::dvec3 wi = glm::normalize(2.0 * woh * h - wo);
  return {wi, pdf(wo, wi)};
}

double Ggx::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0) return 0.0;
  const glm::dvec3 h = half_vector(wo, wi);
  if (glm::dot(wo, h) <= 0.0) return 0.0;
  return G1(wo) * D(h) / (4.0 * wo.z);
}

}  // namespace trillium::brdf
