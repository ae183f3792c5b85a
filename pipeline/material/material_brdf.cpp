#include "pipeline/material/material_brdf.h"

#include <algorithm>

#include "pipeline/material/texture.h"

namespace trillium::material {

brdf::Brdf material_brdf(const pipeline::ResolvedMaterial& material, const glm::dvec2& uv,
                         bool has_uv) {
  const scene::Material& m = material.desc;
  glm::dvec3 base = m.base_color;
  if (has_uv && material.base_color) base *= glm::dvec3(sample_bilinear(*material.base_color, uv));
  switch (m.type) {
    case scene::MaterialType::kLambert:
      return brdf::Brdf::lambert(base);
    case scene::MaterialType::kPhong:
      return brdf::Brdf::phong(base, m.specular, m.exponent);
    case scene::MaterialType::kMetallicRoughness: {
      double metallic = m.metallic, roughness = m.roughness;
      if (has_uv && material.metallic_roughness) {
        const glm::dvec4 t = sample_bilinear(*material.metallic_roughness, uv);
        roughness *= t.y;
        metallic *= t.z;
      }
      return brdf::Brdf::metallic_roughness(base, std::clamp(metallic, 0.0, 1.0),
                                            std::clamp(roughness, 0.0, 1.0));
    }
  }
  return brdf::Brdf::lambert(base);
}

}  // namespace trillium::material
