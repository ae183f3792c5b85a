// Display encoding of linear images: exposure, a tone mapper, then the sRGB transfer function.
// The same formulas are in shaders/tonemap.glsl; tests check they agree.
#pragma once

#include <string_view>

#include <glm/vec3.hpp>

#include "format/image/image.h"

namespace trillium::image {

enum class ToneMapper {
  kLinear,      // clamp to [0, 1]
  kPbrNeutral,  // Khronos PBR Neutral (2024)
  kAces,        // ACES filmic fit (Narkowicz 2015)
};

ToneMapper parse_tone_mapper(std::string_view name);  // "linear", "pbr-neutral", "aces"
std::string_view tone_mapper_name(ToneMapper t);

glm::vec3 tone_map(const glm::vec3& linear, ToneMapper t);
float linear_to_srgb(float v);  // IEC 61966-2-1, input clamped to [0, 1]
float srgb_to_linear(float v);

// exposure_stops scales by 2^stops before tone mapping. Output: display values in [0, 1], RGB.
Image tonemap_to_display(const Image& linear, ToneMapper t = ToneMapper::kPbrNeutral,
                         double exposure_stops = 0.0);

}  // namespace trillium::image
