#include "pipeline/brdf/lambert.h"

#include "pipeline/brdf/warp.h"

namespace trillium::brdf {

glm::dvec3 Lambert::eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
  if (wo.z <= 0.0 || wi.z <= 0.0) return glm::dvec3(0.0);
  return albedo * kInvPi;
}

Sample Lambert::sample(const glm::dvec3& wo, double, const glm::dvec2& u) const {
  if (wo.z <= 0.0) return {};
  const glm::dvec3 wi = square_to_cosine_hemisphere(u);
  return {wi, cosine_hemisphere_pdf(wi)};
}

double Lambert::pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
  return wo.z > 0.0 ? cosine_hemisphere_pdf(wi) : 0.0;
}

}  // namespace trillium::brdf
