// Small analytic control meshes for the subdivision tests.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "pipeline/import/triangle_mesh.h"

namespace trillium::pipeline::testing {

// Area-weighted vertex normals, as the importer makes them.
inline void compute_normals(TriangleMesh& m) {
  m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 n =
        glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    for (int k = 0; k < 3; ++k) m.normals[t[k]] += n;
  }
  for (glm::vec3& n : m.normals) n = glm::normalize(n);
}

// Regular icosahedron with unit circumradius, faces counter-clockwise seen from outside.
inline TriangleMesh icosahedron() {
  TriangleMesh m;
  m.name = "icosahedron";
  const float p = (1.0f + std::sqrt(5.0f)) / 2.0f;
  const float s = 1.0f / std::sqrt(1.0f + p * p);
  const float a = s, b = p * s;
  m.positions = {{-a, b, 0},  {a, b, 0},  {-a, -b, 0}, {a, -b, 0}, {0, -a, b},  {0, a, b},
                 {0, -a, -b}, {0, a, -b}, {b, 0, -a},  {b, 0, a},  {-b, 0, -a}, {-b, 0, a}};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  compute_normals(m);
  return m;
}

// The same icosahedron with every face on its own three vertices and a per-corner uv, as an
// importer leaves a mesh whose uvs are seamed everywhere.
inline TriangleMesh split_icosahedron() {
  const TriangleMesh ico = icosahedron();
  TriangleMesh m;
  m.name = "split icosahedron";
  const glm::vec2 corner_uv[3] = {{0, 0}, {1, 0}, {0, 1}};
  for (size_t f = 0; f < ico.triangles.size(); ++f) {
    glm::uvec3 t;
    for (int k = 0; k < 3; ++k) {
      t[k] = static_cast<uint32_t>(m.positions.size());
      m.positions.push_back(ico.positions[ico.triangles[f][k]]);
      m.uvs.push_back(corner_uv[k] * 0.05f + glm::vec2(0.05f * f, 0.0f));
    }
    m.triangles.push_back(t);
  }
  compute_normals(m);
  return m;
}

// Cube [-1, 1]^3 as 12 triangles, each face's two triangles consecutive; `alternate` flips the
// diagonal on every other face so both triangulations of a quad are exercised.
inline TriangleMesh cube(bool alternate = false) {
  TriangleMesh m;
  m.name = "cube";
  m.quads_source = true;
  m.positions = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const std::array<std::array<uint32_t, 4>, 6> quads = {
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}}};
  for (size_t q = 0; q < quads.size(); ++q) {
    const auto& c = quads[q];
    if (alternate && q % 2 == 1) {
      m.triangles.push_back({c[0], c[1], c[3]});
      m.triangles.push_back({c[1], c[2], c[3]});
    } else {
      m.triangles.push_back({c[0], c[1], c[2]});
      m.triangles.push_back({c[0], c[2], c[3]});
    }
  }
  compute_normals(m);
  return m;
}

// An n x n grid of unit cells in the plane y = height, normal +Y, uv = (x, z) / 4 + (0.1, 0.2),
// tangent +X. Quads as triangle pairs when `quads`.
inline TriangleMesh flat_grid(int n, float height, bool quads) {
  TriangleMesh m;
  m.name = "grid";
  m.quads_source = quads;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const glm::vec3 p(static_cast<float>(i), height, static_cast<float>(j));
      m.positions.push_back(p);
      m.uvs.push_back(glm::vec2(p.x, p.z) / 4.0f + glm::vec2(0.1f, 0.2f));
      m.tangents.push_back({1, 0, 0, 1});
    }
  }
  auto id = [n](int i, int j) { return static_cast<uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Counter-clockwise seen from +Y: (i, j) -> (i, j + 1) -> (i + 1, j + 1) -> (i + 1, j).
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  compute_normals(m);
  return m;
}

}  // namespace trillium::pipeline::testing
