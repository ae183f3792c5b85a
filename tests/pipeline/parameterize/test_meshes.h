// Analytic meshes for the atlas tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "pipeline/import/triangle_mesh.h"
#include "tests/pipeline/subdivide/test_meshes.h"

namespace trillium::pipeline::testing {

// Torus around +Y: major radius R, minor r, nu x nv quads split into triangles.
inline TriangleMesh torus(double R, double r, int nu, int nv) {
  TriangleMesh m;
  m.name = "torus";
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      m.positions.push_back(glm::vec3((R + r * std::cos(v)) * std::cos(u), r * std::sin(v),
                                      (R + r * std::cos(v)) * std::sin(u)));
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>((j % nv) * nu + (i % nu)); };
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      // Outward: (du x dv) points away from the tube's core for this order.
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  compute_normals(m);
  return m;
}

// A square plate y = 0 over [-0.5, 0.5]^2 with a V groove along z at x = 0: depth `depth` for
// |z| < 0.3, fading to none at |z| = 0.4, walls between x = -half_width and +half_width. Its lips
// face up and come within 2 half_width of each other in the plane y = 0, yet are 2 depth apart
// over the surface.
inline TriangleMesh grooved_plate(double depth, double half_width, int cells) {
  TriangleMesh m;
  m.name = "grooved plate";
  std::vector<double> xs;
  for (int i = 0; i <= cells; ++i) {
    const double x = -0.5 + static_cast<double>(i) / cells;
    if (std::abs(x) > 1.5 * half_width) xs.push_back(x);
  }
  xs.insert(xs.end(), {-half_width, 0.0, half_width});
  std::sort(xs.begin(), xs.end());
  const int nx = static_cast<int>(xs.size());
  for (int j = 0; j <= cells; ++j) {
    const double z = -0.5 + static_cast<double>(j) / cells;
    const double fade = std::clamp((0.4 - std::abs(z)) / 0.1, 0.0, 1.0);
    for (double x : xs) m.positions.push_back(glm::vec3(x, x == 0.0 ? -depth * fade : 0.0, z));
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * nx + i); };
  for (int j = 0; j < cells; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  }
  compute_normals(m);
  return m;
}

// The scene's ground: a square of side 2 half at height y, normal +Y, two triangles.
inline TriangleMesh ground_square(float half, float y) {
  TriangleMesh m;
  m.name = "ground";
  m.is_ground = true;
  m.positions = {{-half, y, -half}, {half, y, -half}, {half, y, half}, {-half, y, half}};
  m.normals.assign(4, glm::vec3(0, 1, 0));
  m.triangles = {{0, 3, 2}, {0, 2, 1}};
  return m;
}

}  // namespace trillium::pipeline::testing
