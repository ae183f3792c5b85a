#include "tests/pipeline/reference/test_scenes.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

namespace trillium::testing {

pipeline::TriangleMesh make_sphere(const glm::dvec3& centre, double radius, int levels,
                                   bool smooth) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<unsigned, unsigned>, unsigned> mid;
    auto midpoint = [&](unsigned a, unsigned b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = unsigned(v.size() - 1);
    };
    std::vector<glm::uvec3> g;
    for (const auto& tri : f) {
      const unsigned a = midpoint(tri[0], tri[1]);
      const unsigned b = midpoint(tri[1], tri[2]);
      const unsigned c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f = std::move(g);
  }
  pipeline::TriangleMesh m;
  m.name = "sphere";
  for (const auto& p : v) {
    m.positions.push_back(glm::vec3(centre + radius * p));
    if (smooth) m.normals.push_back(glm::vec3(p));
  }
  m.triangles = f;
  // Counter-clockwise seen from outside: check one face and flip all if needed.
  const glm::dvec3 a = v[f[0][0]], b = v[f[0][1]], c = v[f[0][2]];
  if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0)
    for (auto& tri : m.triangles) std::swap(tri[1], tri[2]);
  return m;
}

pipeline::TriangleMesh make_horizontal_quad(double x0, double x1, double z0, double z1, double y) {
  pipeline::TriangleMesh m;
  m.name = "quad";
  m.positions = {glm::vec3(x0, y, z0), glm::vec3(x0, y, z1), glm::vec3(x1, y, z1),
                 glm::vec3(x1, y, z0)};
  m.normals.assign(4, glm::vec3(0, 1, 0));
  m.triangles = {{0, 1, 2}, {0, 2, 3}};  // counter-clockwise seen from +Y
  return m;
}

pipeline::TriangleMesh make_box(const glm::dvec3& lo, const glm::dvec3& hi) {
  pipeline::TriangleMesh m;
  m.name = "box";
  auto corner = [&](int i) {
    return glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  };
  // Each face: 4 corners counter-clockwise seen from outside, with its normal.
  const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  const glm::vec3 normals[6] = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};
  for (int f = 0; f < 6; ++f) {
    const unsigned base = unsigned(m.positions.size());
    for (int k = 0; k < 4; ++k) {
      m.positions.push_back(corner(faces[f][k]));
      m.normals.push_back(normals[f]);
    }
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

uint32_t SceneBuilder::add_lambert(const glm::dvec3& albedo) {
  pipeline::ResolvedMaterial m;
  m.desc.name = "lambert" + std::to_string(scene.materials.size());
  m.desc.type = scene::MaterialType::kLambert;
  m.desc.base_color = albedo;
  scene.materials.push_back(m);
  return uint32_t(scene.materials.size() - 1);
}

void SceneBuilder::add_mesh(pipeline::TriangleMesh mesh, uint32_t material) {
  mesh.material = material;
  scene.meshes.push_back(std::move(mesh));
}

}  // namespace trillium::testing
