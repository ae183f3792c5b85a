// How each scene material becomes archive lobes and weights (pipeline/slices/lobe_model.h has
// the lobe table):
//
//   Lambert                 1 lobe  "lambert"                          weight albedo
//   Phong                   2 lobes "lambert", "phong-specular"(n)     weights kd, ks
//   metallic-roughness,     2 lobes "mr-uniform-colored"(m, r),        weights b, 1
//     uniform                       "mr-uniform-white"(m, r)
//   metallic-roughness,     1 + 3 R lobes: "mr-diffuse" and, per sampled roughness r_j (R = 1
//     textured                or 3 over the texture's range), "mr-dielectric-specular",
//                             "mr-metal-schlick", "mr-metal-base"; per-texel weights
//                             P1 (1-m) b, P2_j (1-m) beta_j, P3_j m beta_j, P4_j m b beta_j with
//                             beta the linear split of the texel's roughness between neighbours
//
// A uniform material costs its lobes and no weight texture; identical lobes are shared between
// materials (all Lambert materials use the same one).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/import/scene_import.h"
#include "pipeline/slices/lobe_model.h"

namespace trillium::pipeline {

struct MaterialPlan {
  std::string name;
  glm::vec3 base_color{0.8f};
  float metallic = 0.0f, roughness = 0.5f;  // the glTF fallback
  std::vector<int> lobes;                   // into MaterialPlans::lobes
  std::vector<glm::vec3> constant_weights;  // when !spatially_varying
  bool spatially_varying = false;
  std::vector<double> roughness_samples;  // textured metallic-roughness only
};

struct MaterialPlans {
  std::vector<LobeModel> lobes;
  std::vector<MaterialPlan> materials;  // parallel to LoadedScene::materials
};

MaterialPlans plan_materials(const std::vector<ResolvedMaterial>& materials);

// Per-texel lobe weights of a spatially varying material at texture coordinates uv (one RGB per
// entry of plan.lobes).
std::vector<glm::vec3> texel_weights(const ResolvedMaterial& material, const MaterialPlan& plan,
                                     const glm::dvec2& uv, bool has_uv);

}  // namespace trillium::pipeline
