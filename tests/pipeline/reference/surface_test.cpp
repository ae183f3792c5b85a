// Hit-point shading inputs: normal mapping in the mesh's tangent frame and the side rule (the
// texture lookups and material parameters are tested in tests/pipeline/material).
#include "pipeline/reference/surface.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "tests/pipeline/reference/test_scenes.h"

namespace trillium::reference {
namespace {

pipeline::LoadedScene quad_scene(std::shared_ptr<image::Image> normal_map) {
  testing::SceneBuilder b;
  const uint32_t mat = b.add_lambert(glm::dvec3(0.5));
  b.scene.materials[mat].normal = normal_map;
  pipeline::TriangleMesh q = testing::make_horizontal_quad(-1, 1, -1, 1, 0.0);
  // glTF: uv (x, z) / 2 + 0.5, tangent along +u = +X, bitangent N x T w = -Z for w = 1.
  for (const auto& p : q.positions) q.uvs.push_back({p.x / 2 + 0.5f, p.z / 2 + 0.5f});
  q.tangents.assign(4, glm::vec4(1, 0, 0, 1));
  b.add_mesh(q, mat);
  return std::move(b.scene);
}

TEST(Surface, NormalMapTiltsTheShadingNormalInTheTangentFrame) {
  // n_ts = (2 rgb - 1): a map tilted towards +T by 30 degrees and towards +B by 0.
  const double a = 30.0 * 3.14159265358979323846 / 180.0;
  auto nm = std::make_shared<image::Image>(1, 1, 3);
  nm->data = {float(0.5 + 0.5 * std::sin(a)), 0.5f, float(0.5 + 0.5 * std::cos(a))};
  const pipeline::LoadedScene s = quad_scene(nm);
  const pipeline::EmbreeScene tracer(s.meshes);
  const auto hit = tracer.intersect({0.2, 1.0, 0.1}, {0, -1, 0});
  ASSERT_TRUE(hit);
  const SurfacePoint sp = make_surface_point(s, *hit, {0, -1, 0});
  EXPECT_NEAR(sp.position.x, 0.2, 1e-6);
  EXPECT_NEAR(sp.position.y, 0.0, 1e-12);
  EXPECT_EQ(sp.geometric_normal, glm::dvec3(0, 1, 0));
  // T = +X, N = +Y: the shading normal leans towards +X.
  EXPECT_NEAR(sp.frame.n.x, std::sin(a), 1e-6);
  EXPECT_NEAR(sp.frame.n.y, std::cos(a), 1e-6);
  EXPECT_NEAR(sp.frame.n.z, 0.0, 1e-6);
  // A map pointing along +B = N x T = -Z (glTF: up the image, towards decreasing v).
  nm->data = {0.5f, float(0.5 + 0.5 * std::sin(a)), float(0.5 + 0.5 * std::cos(a))};
  const SurfacePoint sq = make_surface_point(quad_scene(nm), *hit, {0, -1, 0});
  EXPECT_NEAR(sq.frame.n.z, -std::sin(a), 1e-6);
  // The flat map (0.5, 0.5, 1) leaves the normal alone.
  nm->data = {0.5f, 0.5f, 1.0f};
  const SurfacePoint sf = make_surface_point(quad_scene(nm), *hit, {0, -1, 0});
  EXPECT_NEAR(glm::length(sf.frame.n - glm::dvec3(0, 1, 0)), 0.0, 1e-7);
}

TEST(Surface, SeenFromBehindShadesTheBackSide) {
  const pipeline::LoadedScene s = quad_scene(nullptr);
  const pipeline::EmbreeScene tracer(s.meshes);
  const auto hit = tracer.intersect({0.2, -1.0, 0.1}, {0, 1, 0});
  ASSERT_TRUE(hit);
  const SurfacePoint sp = make_surface_point(s, *hit, {0, 1, 0});
  EXPECT_EQ(sp.geometric_normal, glm::dvec3(0, -1, 0));
  EXPECT_NEAR(sp.frame.n.y, -1.0, 1e-12);
  // The local frame is orthonormal and right-handed.
  EXPECT_NEAR(glm::dot(sp.frame.t, sp.frame.n), 0.0, 1e-12);
  EXPECT_NEAR(glm::length(glm::cross(sp.frame.n, sp.frame.t) - sp.frame.b), 0.0, 1e-12);
}

}  // namespace
}  // namespace trillium::reference
