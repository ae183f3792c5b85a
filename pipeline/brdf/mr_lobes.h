// The linear decomposition of the glTF metallic-roughness BRDF that the bake projects
// (docs/design.md §5). Splitting Schlick's F = F0 + (1 - F0) F_s into its two terms makes
// f_r linear in the base colour b and the metallic factor m:
//
//   f_r(wo, wi) = sum_k w_k(b, m) P_k(wo, wi; roughness)
//
//   k  name                       P_k                    w_k (per channel)
//   1  "mr-diffuse"               (1 - F_d) / pi         (1 - m) b
//   2  "mr-dielectric-specular"   F_d D Vis              (1 - m)
//   3  "mr-metal-schlick"         F_s D Vis              m
//   4  "mr-metal-base"            (1 - F_s) D Vis        m b
//
// with F_s = (1 - |wo.h|)^5, F_d = 0.04 + 0.96 F_s, D Vis the GGX specular term of ggx.h at
// alpha = roughness^2 (P1 does not depend on the roughness). Every P_k is a scalar,
// non-negative, reciprocal function; together they reproduce MetallicRoughness::eval to
// rounding (tested to 1e-12). The names are stable: archives and tools refer to lobes by them.
//
// Sampling for projection (contract of pipeline/brdf/brdf_sample.h): P1 cosine-weighted,
// P2..P4 by GGX visible normals (the shape of their D Vis factor).
//
// A uniform material (one b and m over the surface) needs only two scalar lobes:
//   f_r = b * colored + white,   colored = (1 - m) P1 + m P4,   white = (1 - m) P2 + m P3.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"
#include "pipeline/brdf/ggx.h"

namespace trillium::brdf {

enum class MrLobe { kDiffuse = 0, kDielectricSpecular = 1, kMetalSchlick = 2, kMetalBase = 3 };
inline constexpr int kMrLobeCount = 4;
inline constexpr std::array<MrLobe, kMrLobeCount> kMrLobes = {
    MrLobe::kDiffuse, MrLobe::kDielectricSpecular, MrLobe::kMetalSchlick, MrLobe::kMetalBase};

std::string_view mr_lobe_name(MrLobe lobe);
std::optional<MrLobe> parse_mr_lobe(std::string_view name);

// w_k(b, m) for k = 1..4 (index k - 1), per channel.
std::array<glm::dvec3, kMrLobeCount> mr_lobe_weights(const glm::dvec3& base_color, double metallic);

// One scalar lobe P_k at a roughness.
class MrLobeBrdf {
 public:
  MrLobeBrdf(MrLobe lobe, double roughness);

  double eval(const glm::dvec3& wo, const glm::dvec3& wi) const;
  Sample sample(const glm::dvec3& wo, const glm::dvec2& u) const;
  double pdf(const glm::dvec3& wo, const glm::dvec3& wi) const;

  MrLobe lobe() const { return lobe_; }
  const Ggx& ggx() const { return ggx_; }

 private:
  MrLobe lobe_;
  Ggx ggx_;
};

// The two lobes of a uniform metallic-roughness material.
class UniformMrLobes {
 public:
  UniformMrLobes(double metallic, double roughness);

  double eval_colored(const glm::dvec3& wo, const glm::dvec3& wi) const;  // (1-m) P1 + m P4
  double eval_white(const glm::dvec3& wo, const glm::dvec3& wi) const;    // (1-m) P2 + m P3
  // b * colored + white: equals MetallicRoughness(b, m, roughness).eval.
  glm::dvec3 eval(const glm::dvec3& base_color, const glm::dvec3& wo, const glm::dvec3& wi) const;

  // colored: a mixture of cosine (P1) and visible-normal (P4) sampling, the cosine
  // probability colored_cosine_probability(wo); white: visible-normal sampling.
  Sample sample_colored(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u) const;
  double pdf_colored(const glm::dvec3& wo, const glm::dvec3& wi) const;
  double colored_cosine_probability(const glm::dvec3& wo) const;
  Sample sample_white(const glm::dvec3& wo, const glm::dvec2& u) const;
  double pdf_white(const glm::dvec3& wo, const glm::dvec3& wi) const;

  double metallic() const { return metallic_; }

 private:
  double metallic_;
  MrLobeBrdf p1_, p2_, p3_, p4_;
};

}  // namespace trillium::brdf
