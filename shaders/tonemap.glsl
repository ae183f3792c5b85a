// Display encoding of linear radiance: exposure, a tone mapper, then the sRGB transfer function.
// The same formulas as format/image/tonemap.{h,cpp}; tests/format/image compiles this file as
// C++ against glm and checks the two agree, so it is written in the common subset of GLSL
// (>= 1.30 / ES 3.00) and C++: float literals carry an f suffix, no in/out qualifiers, no
// swizzle assignment. Include it after the #version line. Input radiance must be non-negative.
//
//   trillium_display_encode(radiance, mapper, exposure_stops) -> sRGB-encoded display value in [0, 1]
//   mapper: TRILLIUM_TONEMAP_LINEAR (clamp), _PBR_NEUTRAL (Khronos PBR Neutral), _ACES
//           (Narkowicz 2015 fit); the values are those of trillium::image::ToneMapper.
#ifndef TRILLIUM_TONEMAP_GLSL
#define TRILLIUM_TONEMAP_GLSL

const int TRILLIUM_TONEMAP_LINEAR = 0;
const int TRILLIUM_TONEMAP_PBR_NEUTRAL = 1;
const int TRILLIUM_TONEMAP_ACES = 2;

// Khronos PBR Neutral: F90 = 0.04, highlight compression from Ks = 0.8 - F90, desaturation
// speed Kd = 0.15.
vec3 trillium_tonemap_pbr_neutral(vec3 color) {
  const float f90 = 0.04f;
  const float ks = 0.8f - f90;
  const float kd = 0.15f;
  float x = min(color.r, min(color.g, color.b));
  float offset = x <= 2.0f * f90 ? x - x * x / (4.0f * f90) : f90;
  color = color - vec3(offset);
  float peak = max(color.r, max(color.g, color.b));
  if (peak <= ks) return color;
  float new_peak = 1.0f - (1.0f - ks) * (1.0f - ks) / (peak + 1.0f - 2.0f * ks);
  float g = 1.0f / (kd * (peak - new_peak) + 1.0f);
  return color * (new_peak / peak) * g + vec3(new_peak) * (1.0f - g);
}

// ACES filmic fit, pre-exposed as published (1.0 maps to about 0.8).
vec3 trillium_tonemap_aces(vec3 x) {
  vec3 y = (x * (2.51f * x + vec3(0.03f))) / (x * (2.43f * x + vec3(0.59f)) + vec3(0.14f));
  return clamp(y, vec3(0.0f), vec3(1.0f));
}

// IEC 61966-2-1, input clamped to [0, 1].
float trillium_linear_to_srgb(float v) {
  v = clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * pow(v, 1.0f / 2.4f) - 0.055f;
}

float trillium_srgb_to_linear(float v) {
  v = clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : pow((v + 0.055f) / 1.055f, 2.4f);
}

vec3 trillium_linear_to_srgb(vec3 c) {
  return vec3(trillium_linear_to_srgb(c.r), trillium_linear_to_srgb(c.g),
              trillium_linear_to_srgb(c.b));
}

// Tone-mapped linear value in [0, 1] (before the sRGB transfer).
vec3 trillium_tonemap(vec3 radiance, int mapper) {
  vec3 c = max(radiance, vec3(0.0f));
  vec3 mapped = c;
  if (mapper == TRILLIUM_TONEMAP_PBR_NEUTRAL) mapped = trillium_tonemap_pbr_neutral(c);
  if (mapper == TRILLIUM_TONEMAP_ACES) mapped = trillium_tonemap_aces(c);
  return clamp(mapped, vec3(0.0f), vec3(1.0f));
}

vec3 trillium_display_encode(vec3 radiance, int mapper, float exposure_stops) {
  return trillium_linear_to_srgb(trillium_tonemap(radiance * exp2(exposure_stops), mapper));
}

#endif  // TRILLIUM_TONEMAP_GLSL
