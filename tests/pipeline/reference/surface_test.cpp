// Hit-point shading inputs: texture lookups (glTF uv convention, bilinear, repeat), material
// parameters from textures, normal mapping in the mesh's tangent frame, and the side rule.
#include "pipeline/reference/surface.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/reference/texture.h"
#include "tests/pipeline/reference/test_scenes.h"

namespace trillium::reference {
namespace {

std::shared_ptr<image::Image> two_by_two() {
  auto img = std::make_shared<image::Image>(2, 2, 3);
  const float v[2][2] = {{0.0f, 1.0f}, {2.0f, 3.0f}};  // [row][col]
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x)
      for (int c = 0; c < 3; ++c) img->at(x, y, c) = v[y][x] + 10.0f * c;
  return img;
}

TEST(Texture, GltfUvConventionBilinearRepeat) {
  const auto img = two_by_two();
  // Texel centres: (0.25, 0.25) is row 0 col 0 (top-left), (0.75, 0.75) row 1 col 1.
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.25, 0.25}).x, 0.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.75, 0.25}).x, 1.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.25, 0.75}).x, 2.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.75, 0.75}).z, 23.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.5, 0.25}).x, 0.5);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.5, 0.5}).x, 1.5);
  // Repeat: u = 0 sits between the last and the first column.
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.0, 0.25}).x, 0.5);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {-0.75, 3.25}).x, 0.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(*img, {0.25, 0.25}).w, 1.0);
}

TEST(Material, TexturesScaleTheFactors) {
  pipeline::ResolvedMaterial m;
  m.desc.type = scene::MaterialType::kMetallicRoughness;
  m.desc.base_color = glm::dvec3(0.5, 1.0, 1.0);
  m.desc.metallic = 0.8;
  m.desc.roughness = 0.5;
  auto bc = std::make_shared<image::Image>(1, 1, 3);
  bc->data = {0.4f, 0.6f, 0.8f};
  auto mr = std::make_shared<image::Image>(1, 1, 3);
  mr->data = {0.0f, 0.6f, 0.25f};  // G roughness, B metallic
  m.base_color = bc;
  m.metallic_roughness = mr;
  const brdf::Brdf b = material_brdf(m, {0.3, 0.7}, true);
  const auto& model = std::get<brdf::MetallicRoughness>(b.model());
  EXPECT_DOUBLE_EQ(model.base_color().x, 0.5 * 0.4f);
  EXPECT_DOUBLE_EQ(model.base_color().y, 1.0 * 0.6f);
  EXPECT_DOUBLE_EQ(model.roughness(), 0.5 * 0.6f);
  EXPECT_DOUBLE_EQ(model.metallic(), 0.8 * 0.25f);
  // Without texture coordinates the factors alone apply.
  const brdf::Brdf untextured = material_brdf(m, {}, false);
  EXPECT_DOUBLE_EQ(std::get<brdf::MetallicRoughness>(untextured.model()).roughness(), 0.5);
}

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
  const RayTracer tracer(s.meshes);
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
  const RayTracer tracer(s.meshes);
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
