// Float helpers whose GLSL twins live in shaders/render/render_math.glsl, written with the same
// operations in the same order so the CPU evaluator and the shaders agree to rounding whatever
// the driver's transcendental functions (llvmpipe's atan differs from libm by ~1.5e-6 rad).
//
//   atan2f_poly(y, x)   atan2 on the full circle from the degree-8 polynomial of
//                       format/conventions/octahedral_map.h (|error| < 1e-7 rad); (0, 0) -> 0
//   acosf_poly(x)       acos(x) = atan2(sqrt(1 - x^2), x), x clamped to [-1, 1]
#pragma once

#include <algorithm>
#include <cmath>

#include "format/conventions/octahedral_map.h"

namespace trillium::runtime {

inline float atan2f_poly(float y, float x) {
  float a = conventions::octahedral_atan2_positive(std::fabs(y), std::fabs(x));
  if (x < 0.0f) a = 3.14159265358979323846f - a;
  if (y < 0.0f) a = -a;
  return a;
}

inline float acosf_poly(float x) {
  const float c = std::clamp(x, -1.0f, 1.0f);
  return atan2f_poly(std::sqrt(std::max(1.0f - c * c, 0.0f)), c);
}

}  // namespace trillium::runtime
