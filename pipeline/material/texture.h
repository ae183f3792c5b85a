// Texture lookups at glTF texture coordinates: (0, 0) is the top-left of the image, u to the
// right, v down; texel (x, y) has its centre at ((x + 0.5) / W, (y + 0.5) / H). Bilinear
// filtering with REPEAT wrapping (glTF's default sampler), no mipmaps: the renderer's pixel
// supersampling does the minification filtering.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "format/image/image.h"

namespace trillium::material {

// RGBA at uv; missing channels read as (grey replicated to RGB; alpha 1).
glm::dvec4 sample_bilinear(const image::Image& img, const glm::dvec2& uv);

}  // namespace trillium::material
