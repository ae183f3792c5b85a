// A material's BRDF at a surface point: the factors of the resolved material times its
// textures' values at the point's TEXCOORD_0, what the reference renderer shades with and what
// the bake splits into texel weights.
//
//   base colour   factor x base colour texture (linear RGB)
//   roughness     factor x metallic-roughness texture G, clamped to [0, 1]
//   metallic      factor x metallic-roughness texture B, clamped to [0, 1]
//
// Without texture coordinates (has_uv false) the factors alone apply.
#pragma once

#include <glm/vec2.hpp>

#include "pipeline/brdf/brdf.h"
#include "pipeline/import/scene_import.h"

namespace trillium::material {

brdf::Brdf material_brdf(const pipeline::ResolvedMaterial& material, const glm::dvec2& uv,
                         bool has_uv);

}  // namespace trillium::material
