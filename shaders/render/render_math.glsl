// Float helpers mirrored by runtime/scene/float_math.h and runtime/cpu/surface_kernel.cpp:
// the same operations in the same order, so CPU and GL agree to rounding whatever the driver's
// transcendental functions. Uses trillium_atan2_positive of octahedral_map.glsl.
#ifndef TRILLIUM_RENDER_MATH_GLSL
#define TRILLIUM_RENDER_MATH_GLSL

#include "octahedral_map.glsl"

// atan2 on the full circle ((0, 0) -> 0).
float trillium_atan2(float y, float x) {
  float a = trillium_atan2_positive(abs(y), abs(x));
  if (x < 0.0) a = 3.14159265358979323846 - a;
  if (y < 0.0) a = -a;
  return a;
}

// v / |v| with an explicit square root (normalize() may use an approximate inversesqrt).
vec3 trillium_unit(vec3 v) { return v / sqrt(dot(v, v)); }

// A unit vector perpendicular to n (format/conventions/local_frame.h any_perpendicular).
vec3 trillium_any_perpendicular(vec3 n) {
  float s = trillium_copysign(1.0, n.z);
  float a = -1.0 / (s + n.z);
  float b = n.x * n.y * a;
  return vec3(1.0 + s * n.x * n.x * a, s * b, -s * n.x);
}

#endif  // TRILLIUM_RENDER_MATH_GLSL
