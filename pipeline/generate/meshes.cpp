#include "pipeline/generate/meshes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

namespace trillium::generate {
namespace {

// Unit icosahedron with counter-clockwise faces seen from outside.
void icosahedron(std::vector<glm::dvec3>& v, std::vector<glm::uvec3>& f) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
       {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
       {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
       {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
}

// One 1 -> 4 split with shared midpoints, so the mesh stays watertight.
void split(std::vector<glm::dvec3>& v, std::vector<glm::uvec3>& f) {
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
  auto mid = [&](uint32_t a, uint32_t b) {
    const auto key = std::minmax(a, b);
    const auto it = midpoint.find(key);
    if (it != midpoint.end()) return it->second;
    const uint32_t i = uint32_t(v.size());
    v.push_back(glm::normalize(v[a] + v[b]));
    midpoint.emplace(key, i);
    return i;
  };
  std::vector<glm::uvec3> out;
  out.reserve(f.size() * 4);
  for (const glm::uvec3& t : f) {
    const uint32_t ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.push_back({t[0], ab, ca});
    out.push_back({t[1], bc, ab});
    out.push_back({t[2], ca, bc});
    out.push_back({ab, bc, ca});
  }
  f = std::move(out);
}

}  // namespace

pipeline::TriangleMesh make_sphere(const glm::dvec3& centre, double radius, int subdivisions,
                                   Shading shading) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw std::invalid_argument("sphere: the radius must be positive, got " +
                                std::to_string(radius));
  if (subdivisions < 0 || subdivisions > 8)
    throw std::invalid_argument("sphere: subdivisions must be in [0, 8], got " +
                                std::to_string(subdivisions));
  std::vector<glm::dvec3> unit;
  std::vector<glm::uvec3> faces;
  icosahedron(unit, faces);
  for (int i = 0; i < subdivisions; ++i) split(unit, faces);

  pipeline::TriangleMesh m;
  m.name = "sphere";
  if (shading == Shading::kSmooth) {
    m.positions.reserve(unit.size());
    m.normals.reserve(unit.size());
    for (const glm::dvec3& u : unit) {
      m.positions.emplace_back(centre + radius * u);
      m.normals.emplace_back(u);
    }
    m.triangles = std::move(faces);
    return m;
  }
  m.positions.reserve(faces.size() * 3);
  m.normals.reserve(faces.size() * 3);
  m.triangles.reserve(faces.size());
  for (const glm::uvec3& t : faces) {
    const glm::dvec3 a = centre + radius * unit[t[0]], b = centre + radius * unit[t[1]],
                     c = centre + radius * unit[t[2]];
    // The normal of the float positions as stored, so that it is the geometric normal the
    // renderers compute from them.
    const glm::vec3 fa(a), fb(b), fc(c);
    const glm::vec3 n = glm::normalize(glm::cross(fb - fa, fc - fa));
    const uint32_t base = uint32_t(m.positions.size());
    for (const glm::vec3& p : {fa, fb, fc}) {
      m.positions.push_back(p);
      m.normals.push_back(n);
    }
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

pipeline::TriangleMesh make_box(const glm::dvec3& centre, const glm::dvec3& half) {
  for (int k = 0; k < 3; ++k) {
    if (!(half[k] > 0.0) || !std::isfinite(half[k]))
      throw std::invalid_argument("box: half-extents must be positive");
  }
  pipeline::TriangleMesh m;
  m.name = "box";
  // Per side: the axis of its normal, its sign; the corners go counter-clockwise about it.
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      glm::dvec3 n(0.0);
      n[axis] = sign;
      // Two tangents with t1 x t2 = n.
      glm::dvec3 t1(0.0), t2(0.0);
      t1[(axis + 1) % 3] = 1.0;
      t2[(axis + 2) % 3] = 1.0;
      if (sign < 0) std::swap(t1, t2);
      const uint32_t base = uint32_t(m.positions.size());
      const std::array<glm::dvec2, 4> corners = {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}};
      for (const glm::dvec2& c : corners) {
        m.positions.emplace_back(centre + half * (n + c.x * t1 + c.y * t2));
        m.normals.emplace_back(n);
      }
      m.triangles.push_back({base, base + 1, base + 2});
      m.triangles.push_back({base, base + 2, base + 3});
    }
  }
  return m;
}

}  // namespace trillium::generate
