#include "runtime/scene/lobe_models.h"

#include <algorithm>
#include <bit>

namespace trillium::runtime {
namespace {

// The bake's smallest GGX width (pipeline/brdf/ggx.h kMinAlpha).
constexpr double kMinAlpha = 1e-6;
constexpr double kDielectricF0 = 0.04;

uint32_t bits(float f) {
  return std::bit_cast<uint32_t>(f);
}

}  // namespace

AnalyticLobe analytic_lobe(std::string_view kind, double roughness,
                           std::optional<double> metallic) {
  AnalyticLobe a;
  a.alpha = static_cast<float>(std::clamp(roughness * roughness, kMinAlpha, 1.0));
  a.known = true;
  if (kind == "lambert") {
    a.lambert = 1.0f;
  } else if (kind == "mr-diffuse") {
    a.diffuse = 1.0f;
  } else if (kind == "mr-dielectric-specular") {
    a.c0 = float(kDielectricF0), a.c1 = float(1.0 - kDielectricF0), a.cosine_fraction = 0.0f;
  } else if (kind == "mr-metal-schlick") {
    a.c1 = 1.0f, a.cosine_fraction = 0.0f;
  } else if (kind == "mr-metal-base") {
    a.c0 = 1.0f, a.c1 = -1.0f, a.cosine_fraction = 0.0f;
  } else if ((kind == "mr-uniform-colored" || kind == "mr-uniform-white") && metallic) {
    const double m = std::clamp(*metallic, 0.0, 1.0);
    if (kind == "mr-uniform-colored") {
      a.diffuse = float(1.0 - m), a.c0 = float(m), a.c1 = float(-m);
      a.cosine_fraction = float((1.0 - m) / 2.0);
    } else {
      a.c0 = float(kDielectricF0 * (1.0 - m));
      a.c1 = float((1.0 - kDielectricF0) * (1.0 - m) + m);
      a.cosine_fraction = 0.0f;
    }
  } else {
    return AnalyticLobe{};
  }
  return a;
}

std::array<glm::uvec4, 2> lobe_model_records(const AnalyticLobe& l) {
  return {glm::uvec4(l.known ? 1u : 0u, bits(l.alpha), bits(l.lambert), bits(l.diffuse)),
          glm::uvec4(bits(l.c0), bits(l.c1), bits(l.cosine_fraction), 0u)};
}

}  // namespace trillium::runtime
