// A material's BRDF at a surface point: texture lookups (glTF uv convention, bilinear, repeat)
// and material parameters from textures.
#include "pipeline/material/material_brdf.h"

#include <memory>
#include <variant>

#include <gtest/gtest.h>

#include "pipeline/material/texture.h"

namespace trillium::material {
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

}  // namespace
}  // namespace trillium::material
