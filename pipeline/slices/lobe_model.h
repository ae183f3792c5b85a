// The scalar lobes a material is baked as (docs/design.md §5): B = sum_k weight_k B(L, V, P_k),
// each P_k(wo, wi) a scalar, non-negative BRDF term projected (times cos) per view slice, each
// weight_k RGB (constant, or per texel for spatially varying materials).
//
//   kind                       P_k                              weight             views
//   "lambert"                  1 / pi                           albedo / kd        constant
//   "mr-uniform-colored"       (1-m) P1 + m P4  (mr_lobes.h)    base colour        grid
//   "mr-uniform-white"         (1-m) P2 + m P3                  1                  grid
//   "mr-diffuse"               P1                               (1-m) b  per texel grid
//   "mr-dielectric-specular"   P2                               (1-m)    per texel grid
//   "mr-metal-schlick"         P3                               m        per texel grid
//   "mr-metal-base"            P4                               m b      per texel grid
//   "phong-specular"           (n+2)/(2 pi) max(0, r.wi)^n      ks                 grid
//
// The uniform metallic-roughness lobes depend on m and the roughness; the per-texel ones on the
// roughness only (spatially varying roughness is carried by lobes at a few sampled roughnesses,
// with per-texel weights split between the two nearest).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/lambert.h"
#include "pipeline/brdf/mr_lobes.h"
#include "pipeline/brdf/phong.h"

namespace trillium::pipeline {

class LobeModel {
 public:
  static LobeModel lambert();
  static LobeModel mr_uniform(bool colored, double metallic, double roughness);
  static LobeModel mr_term(brdf::MrLobe lobe, double roughness);
  static LobeModel phong_specular(double exponent);

  const std::string& kind() const { return kind_; }
  double roughness() const { return roughness_; }  // perceptual; the Phong exponent for Phong
  double metallic() const { return metallic_; }
  bool view_dependent() const { return kind_ != "lambert"; }
  // Whether P holds a GGX term (roughness^2 its alpha): every metallic-roughness term but the
  // diffuse one, and the uniform coloured lobe only where it holds the metal's (m > 0; at m = 0 it
  // is the diffuse term alone).
  bool has_ggx_term() const;

  // f (without the cosine), a sampling density for projecting it, and that density.
  double eval(const glm::dvec3& wo, const glm::dvec3& wi) const;
  brdf::Sample sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;

 private:
  struct UniformColored {
    brdf::UniformMrLobes lobes;
  };
  struct UniformWhite {
    brdf::UniformMrLobes lobes;
  };
  using Impl =
      std::variant<brdf::Lambert, UniformColored, UniformWhite, brdf::MrLobeBrdf, brdf::Phong>;

  LobeModel(std::string kind, double roughness, double metallic, Impl impl)
      : kind_(std::move(kind)),
        roughness_(roughness),
        metallic_(metallic),
        impl_(std::move(impl)) {}

  std::string kind_;
  double roughness_ = 0.0, metallic_ = 0.0;
  Impl impl_;
};

}  // namespace trillium::pipeline
