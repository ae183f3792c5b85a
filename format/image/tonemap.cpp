// The tone mappers, in float like shaders/tonemap.glsl (the tests compile that file against
// glm and compare), following the published formulas:
//  - Khronos PBR Neutral (KhronosGroup/ToneMapping, PBR_Neutral/README.md): F90 = 0.04,
//    Ks = 0.8 - F90, Kd = 0.15.
//  - ACES filmic fit (Narkowicz 2015): x (2.51 x + 0.03) / (x (2.43 x + 0.59) + 0.14), which is
//    pre-exposed (1.0 maps to about 0.8), so it is applied as published, without a 0.6 scale.
#include "format/image/tonemap.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trillium::image {
namespace {

// Non-negative and finite-or-infinite: NaN and negative values become 0 (the mappers are
// defined for non-negative input only).
float non_negative(float v) {
  return v > 0.0f ? v : 0.0f;
}

glm::vec3 pbr_neutral(glm::vec3 c) {
  constexpr float kF90 = 0.04f;
  constexpr float kKs = 0.8f - kF90;
  constexpr float kKd = 0.15f;
  const float x = std::min(c.r, std::min(c.g, c.b));
  const float f = x <= 2.0f * kF90 ? x - x * x / (4.0f * kF90) : kF90;
  c -= f;
  const float p = std::max(c.r, std::max(c.g, c.b));
  if (p <= kKs) return c;
  const float pn = 1.0f - (1.0f - kKs) * (1.0f - kKs) / (p + 1.0f - 2.0f * kKs);
  const float g = 1.0f / (kKd * (p - pn) + 1.0f);
  return c * (pn / p) * g + glm::vec3(pn) * (1.0f - g);
}

float aces(float x) {
  const float y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
  return std::clamp(y, 0.0f, 1.0f);
}

}  // namespace

ToneMapper parse_tone_mapper(std::string_view name) {
  if (name == "linear") return ToneMapper::kLinear;
  if (name == "pbr-neutral") return ToneMapper::kPbrNeutral;
  if (name == "aces") return ToneMapper::kAces;
  throw std::invalid_argument("unknown tone mapper '" + std::string(name) +
                              "' (use linear, pbr-neutral or aces)");
}

std::string_view tone_mapper_name(ToneMapper t) {
  switch (t) {
    case ToneMapper::kLinear:
      return "linear";
    case ToneMapper::kPbrNeutral:
      return "pbr-neutral";
    case ToneMapper::kAces:
      return "aces";
  }
  return "unknown";
}

glm::vec3 tone_map(const glm::vec3& linear, ToneMapper t) {
  const glm::vec3 c(non_negative(linear.r), non_negative(linear.g), non_negative(linear.b));
  glm::vec3 out;
  switch (t) {
    case ToneMapper::kLinear:
      out = c;
      break;
    case ToneMapper::kPbrNeutral:
      out = pbr_neutral(c);
      break;
    case ToneMapper::kAces:
      out = glm::vec3(aces(c.r), aces(c.g), aces(c.b));
      break;
  }
  // PBR Neutral maps [0, inf) into [0, 1) up to rounding; the clamp makes the range exact.
  return glm::vec3(std::clamp(out.r, 0.0f, 1.0f), std::clamp(out.g, 0.0f, 1.0f),
                   std::clamp(out.b, 0.0f, 1.0f));
}

float linear_to_srgb(float v) {
  v = std::clamp(non_negative(v), 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float v) {
  v = std::clamp(non_negative(v), 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

Image tonemap_to_display(const Image& linear, ToneMapper t, double exposure_stops) {
  if (linear.channels < 1 || linear.channels > 4) {
    throw std::invalid_argument("tonemap_to_display: " + std::to_string(linear.channels) +
                                " channels");
  }
  const float scale = static_cast<float>(std::exp2(exposure_stops));
  Image out(linear.width, linear.height, 3);
  for (size_t p = 0; p < linear.pixel_count(); ++p) {
    const float* in = &linear.data[p * linear.channels];
    const glm::vec3 rgb = linear.channels >= 3 ? glm::vec3(in[0], in[1], in[2]) : glm::vec3(in[0]);
    const glm::vec3 d = tone_map(rgb * scale, t);
    for (int c = 0; c < 3; ++c) out.data[p * 3 + c] = linear_to_srgb(d[c]);
  }
  return out;
}

}  // namespace trillium::image
