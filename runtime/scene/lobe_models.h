// The analytic form of an archive lobe, for the glossy occlusion form (render_layout.h, lobe
// model records): what the bake projected, named by the lobe's kind and roughness
// (format/spec/README.md, lobe kinds), written as one family so that a shader evaluates every
// kind with the same code:
//
//   P(wi; wo) = cos(theta_i) [lambert / pi + diffuse (1 - F_d) / pi + D Vis (c0 + c1 F_s)]
//
//   kind                      lambert  diffuse  c0           c1                 cosine fraction
//   "lambert"                 1        0        0            0                  1
//   "mr-diffuse"              0        1        0            0                  1
//   "mr-dielectric-specular"  0        0        0.04         0.96               0
//   "mr-metal-schlick"        0        0        0            1                  0
//   "mr-metal-base"           0        0        1            -1                 0
//   "mr-uniform-colored"(m)   0        1 - m    m            -m                 (1 - m) / 2
//   "mr-uniform-white"(m)     0        0        0.04 (1 - m) 0.96 (1 - m) + m   0
//
// with alpha = roughness^2 (at least 1e-6, as the bake's GGX). The cosine fraction is the share
// of the quadrature's samples drawn from the cosine rather than from the GGX visible normals.
// The uniform lobes depend on the metallic factor, which a lobe does not store: the materials
// that use it do (a uniform lobe is shared only by materials with the same factors). Kinds
// without such a form ("phong-specular", unknown ones) are not known, and a sample that blends
// one keeps the plain triple product.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include <glm/vec4.hpp>

namespace trillium::runtime {

struct AnalyticLobe {
  bool known = false;
  float alpha = 0.0f, lambert = 0.0f, diffuse = 0.0f, c0 = 0.0f, c1 = 0.0f;
  float cosine_fraction = 1.0f;
};

// The form of a lobe kind; `metallic` is needed by the uniform metallic-roughness kinds only
// (without it they are not known).
AnalyticLobe analytic_lobe(std::string_view kind, double roughness, std::optional<double> metallic);

// The two lobe-model records of render_layout.h.
std::array<glm::uvec4, 2> lobe_model_records(const AnalyticLobe& lobe);

}  // namespace trillium::runtime
