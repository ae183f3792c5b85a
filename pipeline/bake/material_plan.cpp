#include "pipeline/bake/material_plan.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pipeline/brdf/brdf.h"
#include "pipeline/material/material_brdf.h"

namespace trillium::pipeline {
namespace {

int add_lobe(MaterialPlans& plans, std::map<std::string, int>& index, LobeModel lobe) {
  const std::string key =
      fmt::format("{}|{:.17g}|{:.17g}", lobe.kind(), lobe.roughness(), lobe.metallic());
  auto [it, inserted] = index.try_emplace(key, static_cast<int>(plans.lobes.size()));
  if (inserted) plans.lobes.push_back(std::move(lobe));
  return it->second;
}

// Roughness range of a metallic-roughness texture (G channel) times the factor.
std::vector<double> roughness_samples(const ResolvedMaterial& m) {
  const double factor = m.desc.roughness;
  if (!m.metallic_roughness) return {factor};
  const image::Image& t = *m.metallic_roughness;
  double lo = 1, hi = 0;
  for (size_t i = 0; i < t.pixel_count(); ++i) {
    const double g = t.channels >= 2 ? t.data[i * t.channels + 1] : t.data[i * t.channels];
    lo = std::min(lo, g), hi = std::max(hi, g);
  }
  lo = std::clamp(lo * factor, 0.0, 1.0), hi = std::clamp(hi * factor, 0.0, 1.0);
  if (hi - lo < 0.02) return {(lo + hi) / 2};
  return {lo, (lo + hi) / 2, hi};
}

}  // namespace

MaterialPlans plan_materials(const std::vector<ResolvedMaterial>& materials) {
  MaterialPlans plans;
  std::map<std::string, int> index;
  for (const ResolvedMaterial& rm : materials) {
    const scene::Material& m = rm.desc;
    MaterialPlan p;
    p.name = m.name;
    p.base_color = glm::vec3(m.base_color);
    p.metallic = static_cast<float>(m.metallic);
    p.roughness = static_cast<float>(m.roughness);
    const bool textured_color = rm.base_color != nullptr;
    switch (m.type) {
      case scene::MaterialType::kLambert:
        p.lobes = {add_lobe(plans, index, LobeModel::lambert())};
        p.constant_weights = {glm::vec3(m.base_color)};
        p.spatially_varying = textured_color;
        break;
      case scene::MaterialType::kPhong:
        p.lobes = {add_lobe(plans, index, LobeModel::lambert()),
                   add_lobe(plans, index, LobeModel::phong_specular(m.exponent))};
        p.constant_weights = {glm::vec3(m.base_color), glm::vec3(m.specular)};
        p.spatially_varying = textured_color;
        break;
      case scene::MaterialType::kMetallicRoughness:
        if (!textured_color && !rm.metallic_roughness) {
          p.lobes = {add_lobe(plans, index, LobeModel::mr_uniform(true, m.metallic, m.roughness)),
                     add_lobe(plans, index, LobeModel::mr_uniform(false, m.metallic, m.roughness))};
          p.constant_weights = {glm::vec3(m.base_color), glm::vec3(1.0f)};
        } else {
          p.spatially_varying = true;
          p.roughness_samples = roughness_samples(rm);
          p.lobes.push_back(
              add_lobe(plans, index, LobeModel::mr_term(brdf::MrLobe::kDiffuse, 0.0)));
          for (double r : p.roughness_samples) {
            p.lobes.push_back(
                add_lobe(plans, index, LobeModel::mr_term(brdf::MrLobe::kDielectricSpecular, r)));
            p.lobes.push_back(
                add_lobe(plans, index, LobeModel::mr_term(brdf::MrLobe::kMetalSchlick, r)));
            p.lobes.push_back(
                add_lobe(plans, index, LobeModel::mr_term(brdf::MrLobe::kMetalBase, r)));
          }
        }
        break;
    }
    plans.materials.push_back(std::move(p));
  }
  return plans;
}

std::vector<glm::vec3> texel_weights(const ResolvedMaterial& material, const MaterialPlan& plan,
                                     const glm::dvec2& uv, bool has_uv) {
  const brdf::Brdf b = material::material_brdf(material, uv, has_uv);
  const scene::Material& m = material.desc;
  switch (m.type) {
    case scene::MaterialType::kLambert:
      return {glm::vec3(std::get<brdf::Lambert>(b.model()).albedo)};
    case scene::MaterialType::kPhong: {
      const auto& ph = std::get<brdf::Phong>(b.model());
      return {glm::vec3(ph.kd()), glm::vec3(ph.ks())};
    }
    case scene::MaterialType::kMetallicRoughness: {
      const auto& mr = std::get<brdf::MetallicRoughness>(b.model());
      const glm::dvec3 base = mr.base_color();
      const double metal = mr.metallic(), r = mr.roughness();
      std::vector<glm::vec3> w(plan.lobes.size(), glm::vec3(0.0f));
      w[0] = glm::vec3((1 - metal) * base);
      // Split the texel's roughness linearly between the two nearest samples.
      const auto& rs = plan.roughness_samples;
      size_t j0 = 0, j1 = 0;
      double f = 0;
      if (rs.size() > 1) {
        j1 = 1;
        while (j1 + 1 < rs.size() && r > rs[j1]) ++j1;
        j0 = j1 - 1;
        f = std::clamp((r - rs[j0]) / (rs[j1] - rs[j0]), 0.0, 1.0);
      }
      auto add = [&](size_t j, double beta) {
        if (beta == 0) return;
        w[1 + 3 * j] += glm::vec3(glm::dvec3((1 - metal) * beta));
        w[2 + 3 * j] += glm::vec3(glm::dvec3(metal * beta));
        w[3 + 3 * j] += glm::vec3(metal * beta * base);
      };
      add(j0, 1 - f);
      if (j1 != j0) add(j1, f);
      return w;
    }
  }
  return {};
}

}  // namespace trillium::pipeline
