// Robust ray origins off a surface (Wächter and Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems, 2019): the hit point is moved along the geometric normal
// by a fixed number of float ulps of each coordinate (a fixed absolute amount near the origin),
// so the offset scales with the floating-point error of the point itself: no acne at any scene
// scale, and walls thicker than a few hundred ulps of their coordinates do not leak.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/vec3.hpp>

namespace trillium::pipeline {

// p: a point on the surface; n: the geometric normal on the side the ray leaves from (unit).
inline glm::vec3 offset_ray_origin(const glm::vec3& p, const glm::vec3& n) {
  constexpr float kOrigin = 1.0f / 32.0f;
  constexpr float kFloatScale = 1.0f / 65536.0f;
  constexpr float kIntScale = 256.0f;
  glm::vec3 out;
  for (int a = 0; a < 3; ++a) {
    const int32_t of = static_cast<int32_t>(kIntScale * n[a]);
    const int32_t bits = std::bit_cast<int32_t>(p[a]);
    const float moved = std::bit_cast<float>(bits + (p[a] < 0 ? -of : of));
    out[a] = std::fabs(p[a]) < kOrigin ? p[a] + kFloatScale * n[a] : moved;
  }
  return out;
}

}  // namespace trillium::pipeline
