// IEEE 754 binary16 ("half") conversions, exact and portable (no F16C dependence), so the CPU and
// a GPU's half-float textures agree bit for bit.
//
//   float_to_half   round to nearest, ties to even; subnormals kept; beyond 65504 rounds to
//                   infinity exactly as IEEE specifies (callers that must not produce
//                   infinities check half_is_finite or the input range first)
//   half_to_float   exact (every half is a float)
#pragma once

#include <cstdint>

namespace trillium::format {

inline constexpr float kHalfMax = 65504.0f;

uint16_t float_to_half(float f);
float half_to_float(uint16_t h);
inline bool half_is_finite(uint16_t h) {
  return (h & 0x7c00u) != 0x7c00u;
}

}  // namespace trillium::format
