// Geometry of spherical triangles on the unit sphere.
#pragma once

#include <glm/vec3.hpp>

namespace trillium::basis {

// Exact solid angle of the spherical triangle (a, b, c), unit vectors, any orientation; result in
// [0, 2 pi). Van Oosterom-Strackee, tan(omega / 2) = |a . (b x c)| / (1 + a.b + b.c + c.a), with
// the triple product taken on the edge vectors (b - a, c - a) and evaluated in long double so it
// keeps full relative precision for tiny triangles (no cancellation in the numerator, and the
// denominator tends to 4).
double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c);

// Signed orientation determinant det(u, v, p) = p . (u x v), in double. Exactly antisymmetric in
// (u, v), which point location relies on.
inline double orient(const glm::dvec3& u, const glm::dvec3& v, const glm::dvec3& p) {
  const double cx = u.y * v.z - u.z * v.y;
  const double cy = u.z * v.x - u.x * v.z;
  const double cz = u.x * v.y - u.y * v.x;
  return p.x * cx + p.y * cy + p.z * cz;
}

}  // namespace trillium::basis
