// The CPU rasterizer against brute-force ray casting: at every sample whose ray hits a triangle
// well inside (every barycentric >= 1e-3), the id is the nearest hit's, the perspective-correct
// barycentrics equal the ray's to 4 / 512 over the triangle's smallest altitude in pixels (the
// vertices snap to 1/256 pixel) and the depth is near / (d . f) to 2e-4 relative; samples
// on shared edges are covered exactly once (top-left rule, checked on a fan of triangles meeting
// at sample centres); triangles crossing the near plane are clipped, not dropped.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "runtime/cpu/rasterizer.h"
#include "runtime/cpu/shading_kernel.h"
#include "runtime/scene/render_frame.h"
#include "tests/runtime/scene/analytic_scene.h"

namespace trillium::cpu {
namespace {

struct RayHit {
  uint32_t id = 0;
  double t = std::numeric_limits<double>::infinity();
  glm::dvec3 bary{0.0};
  double min_bary = 0.0;
};

RayHit cast(std::span<const gpu::RenderVertex> v, std::span<const glm::uvec4> tris,
            const glm::dvec3& o, const glm::dvec3& d) {
  RayHit best;
  for (size_t i = 0; i < tris.size(); ++i) {
    const glm::dvec3 p0(v[tris[i].x].position), p1(v[tris[i].y].position),
        p2(v[tris[i].z].position);
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0, pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::fabs(det) < 1e-300) continue;
    const glm::dvec3 tv = o - p0;
    const double u = glm::dot(tv, pv) / det;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double w = glm::dot(d, qv) / det, t = glm::dot(e2, qv) / det;
    if (u < 0 || w < 0 || u + w > 1 || t <= 0 || t >= best.t) continue;
    best.id = uint32_t(i) + 1;
    best.t = t;
    best.bary = {1 - u - w, u, w};
    best.min_bary = std::min({1 - u - w, u, w});
  }
  return best;
}

TEST(Rasterizer, MatchesRayCastingInsideTriangles) {
  const runtime::ResidentScene scene = testing::analytic_resident_scene();
  runtime::ImageSpec spec;
  spec.width = 96;
  spec.height = 64;
  spec.camera.position = {1.6, 1.3, 2.4};
  spec.camera.target = {0.0, 0.4, 0.0};
  spec.camera.fov_y_deg = 40;
  runtime::ShadingOptions o;
  const gpu::RenderFrame f = runtime::make_render_frame(scene, o, spec);
  const float near = 1e-3f;
  const IdBuffer ids = rasterize(scene.vertices, scene.triangles, f, near);
  int checked = 0, background = 0;
  for (int y = 0; y < ids.height; ++y) {
    for (int x = 0; x < ids.width; ++x) {
      const glm::dvec3 d(camera_ray(f, x + 0.5f, y + 0.5f));
      const RayHit h = cast(scene.vertices, scene.triangles, glm::dvec3(f.camera_position), d);
      const size_t at = size_t(y) * ids.width + x;
      if (h.id == 0) {
        EXPECT_EQ(ids.ids[at], 0u) << x << "," << y;
        ++background;
        continue;
      }
      if (h.min_bary < 1e-3) continue;
      ++checked;
      ASSERT_EQ(ids.ids[at], h.id) << x << "," << y;
      // Snapping moves each vertex by up to 1/512 pixel: the barycentrics move by up to about
      // 3 / 512 over the triangle's smallest screen altitude.
      glm::dvec2 q[3];
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 p = glm::dvec3(scene.vertices[scene.triangles[h.id - 1][k]].position) -
                             glm::dvec3(f.camera_position);
        const double zc = glm::dot(p, glm::dvec3(f.camera_forward));
        q[k] = {
            (glm::dot(p, glm::dvec3(f.camera_right)) / (zc * f.image.x) * 0.5 + 0.5) * ids.width,
            (glm::dot(p, glm::dvec3(f.camera_up)) / (zc * f.image.y) * 0.5 + 0.5) * ids.height};
      }
      const double area2 =
          std::fabs((q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[1].y - q[0].y) * (q[2].x - q[0].x));
      const double longest =
          std::max({glm::length(q[1] - q[0]), glm::length(q[2] - q[1]), glm::length(q[0] - q[2])});
      const double tol = 4.0 / 512.0 / (area2 / longest) + 1e-5;
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(ids.barycentrics[at][k], h.bary[k], tol) << x << "," << y;
      const double zc = h.t * glm::dot(d, glm::dvec3(f.camera_forward));
      EXPECT_NEAR(ids.depth[at], near / zc, 2e-4 * near / zc);
    }
  }
  EXPECT_GT(checked, ids.width * ids.height / 3);
  EXPECT_GT(background, 0);
}

// A fan of 8 triangles around a vertex at a sample centre, with edges through sample centres:
// every sample inside the fan's square is covered by exactly one triangle.
TEST(Rasterizer, SharedEdgesAreCoveredExactlyOnce) {
  gpu::RenderFrame f{};
  f.camera_position = glm::vec4(0, 0, 0, 1);
  f.camera_forward = glm::vec4(0, 0, -1, 0);
  f.camera_right = glm::vec4(1, 0, 0, 0);
  f.camera_up = glm::vec4(0, 1, 0, 0);
  f.image = glm::vec4(1.0f, 1.0f, 16.0f, 16.0f);
  f.target = {1, 16, 16, 0};
  // Window x = (x_ndc + 1) 8: ndc of sample centre i is (i + 0.5) / 8 - 1. At depth 1 (z = -1).
  auto at = [](float i, float j) {
    gpu::RenderVertex v{};
    v.position = glm::vec4((i + 0.5f) / 8.0f - 1.0f, (j + 0.5f) / 8.0f - 1.0f, -1.0f, 1.0f);
    return v;
  };
  std::vector<gpu::RenderVertex> verts = {at(7, 7)};
  const float ring[8][2] = {{3, 3}, {7, 3}, {11, 3}, {11, 7}, {11, 11}, {7, 11}, {3, 11}, {3, 7}};
  for (const auto& r : ring) verts.push_back(at(r[0], r[1]));
  std::vector<int> count(16 * 16, 0);
  for (uint32_t k = 0; k < 8; ++k) {
    const std::vector<glm::uvec4> one = {glm::uvec4(0u, 1u + k, 1u + (k + 1) % 8, 0u)};
    const IdBuffer ids = rasterize(verts, one, f, 1e-3f);
    for (size_t i = 0; i < ids.ids.size(); ++i) count[i] += ids.ids[i] != 0 ? 1 : 0;
  }
  int inside = 0;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      const int gl_y = 15 - y;
      const bool in = x >= 3 && x <= 11 && gl_y >= 3 && gl_y <= 11;
      const bool interior = x > 3 && x < 11 && gl_y > 3 && gl_y < 11;
      if (interior) {
        EXPECT_EQ(count[size_t(y) * 16 + x], 1) << x << "," << gl_y;
        ++inside;
      }
      if (!in) {
        EXPECT_EQ(count[size_t(y) * 16 + x], 0) << x << "," << gl_y;
      }
    }
  }
  EXPECT_EQ(inside, 49);
}

TEST(Rasterizer, ClipsTrianglesCrossingTheNearPlane) {
  gpu::RenderFrame f{};
  f.camera_position = glm::vec4(0, 0, 0, 1);
  f.camera_forward = glm::vec4(0, 0, -1, 0);
  f.camera_right = glm::vec4(1, 0, 0, 0);
  f.camera_up = glm::vec4(0, 1, 0, 0);
  f.image = glm::vec4(1.0f, 1.0f, 8.0f, 8.0f);
  f.target = {1, 8, 8, 0};
  // A floor below the camera reaching behind it: the part in front is drawn.
  std::vector<gpu::RenderVertex> v(3);
  v[0].position = glm::vec4(-10, -1, 5, 1);
  v[1].position = glm::vec4(10, -1, 5, 1);
  v[2].position = glm::vec4(0, -1, -20, 1);
  const IdBuffer ids = rasterize(v, std::vector<glm::uvec4>{{0, 1, 2, 0}}, f, 0.01f);
  int covered = 0;
  for (uint32_t id : ids.ids) covered += id != 0;
  EXPECT_GT(covered, 8);
  EXPECT_EQ(ids.at(4, 0), 0u);  // the top row looks above the horizon
  EXPECT_EQ(ids.at(4, 7), 1u);
}

}  // namespace
}  // namespace trillium::cpu
