// Float helpers whose GLSL twins live in shaders/render/render_math.glsl, written with the same
// operations in the same order so the CPU evaluator and the shaders agree to rounding whatever
// the driver's transcendental functions (llvmpipe's atan differs from libm by ~1.5e-6 rad).
//
//   atan2f_poly(y, x)   atan2 on the full circle from the degree-8 polynomial of
//                       format/conventions/octahedral_map.h (|error| < 1e-7 rad); (0, 0) -> 0
#pragma once

#include <cmath>

#include "format/conventions/octahedral_map.h"

namespace trillium::runtime {

inline float atan2f_poly(float y, float x) {
  float a = conventions::octahedral_atan2_positive(std::fabs(y), std::fabs(x));
  if (x < 0.0f) a = 3.14159265358979323846f - a;
  if (y < 0.0f) a = -a;
  return a;
}

}  // namespace trillium::runtime
