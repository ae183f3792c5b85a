#include "format/basis/spherical_triangle.h"

#include <cmath>

namespace trillium::basis {

double solid_angle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  using ld = long double;
  const ld ax = a.x, ay = a.y, az = a.z;
  const ld ux = ld(b.x) - ax, uy = ld(b.y) - ay, uz = ld(b.z) - az;
  const ld vx = ld(c.x) - ax, vy = ld(c.y) - ay, vz = ld(c.z) - az;
  // a . (u x v) == a . (b x c) exactly in real arithmetic.
  const ld num = ax * (uy * vz - uz * vy) + ay * (uz * vx - ux * vz) + az * (ux * vy - uy * vx);
  const ld ab = ax * b.x + ay * b.y + az * b.z;
  const ld bc = ld(b.x) * c.x + ld(b.y) * c.y + ld(b.z) * c.z;
  const ld ca = ld(c.x) * ax + ld(c.y) * ay + ld(c.z) * az;
  const ld den = 1.0L + ab + bc + ca;
  ld omega = 2.0L * std::atan2(std::fabs(num), den);
  return static_cast<double>(omega);
}

}  // namespace trillium::basis
