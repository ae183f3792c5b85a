// One BRDF of any of the models, chosen at run time: what the reference renderer (and the
// bake) evaluate at a surface point once its material parameters (textures applied) are known.
// Frame and contract: pipeline/brdf/brdf_sample.h. The models themselves are in lambert.h,
// metallic_roughness.h and phong.h.
#pragma once

#include <variant>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"
#include "pipeline/brdf/lambert.h"
#include "pipeline/brdf/metallic_roughness.h"
#include "pipeline/brdf/phong.h"

namespace trillium::brdf {

class Brdf {
 public:
  using Model = std::variant<Lambert, MetallicRoughness, Phong>;

  explicit Brdf(Model model) : model_(std::move(model)) {}
  static Brdf lambert(const glm::dvec3& albedo) { return Brdf(Lambert{albedo}); }
  static Brdf metallic_roughness(const glm::dvec3& base_color, double metallic, double roughness) {
    return Brdf(MetallicRoughness(base_color, metallic, roughness));
  }
  static Brdf phong(const glm::dvec3& kd, const glm::dvec3& ks, double exponent) {
    return Brdf(Phong(kd, ks, exponent));
  }

  glm::dvec3 eval(const glm::dvec3& wo, const glm::dvec3& wi) const {
    return std::visit([&](const auto& m) { return m.eval(wo, wi); }, model_);
  }
  Sample sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const {
    return std::visit([&](const auto& m) { return m.sample(wo, u_lobe, u); }, model_);
  }
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const {
    return std::visit([&](const auto& m) { return m.pdf(wo, wi); }, model_);
  }
  const Model& model() const { return model_; }

 private:
  Model model_;
};

}  // namespace trillium::brdf
