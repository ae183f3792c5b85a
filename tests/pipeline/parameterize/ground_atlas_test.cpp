// The ground's atlas: one planar chart over a square around the objects, clamped outside.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/parameterize/atlas.h"
#include "pipeline/subdivide/subdivide.h"
#include "tests/pipeline/parameterize/atlas_checks.h"
#include "tests/pipeline/parameterize/test_meshes.h"

namespace trillium::pipeline::parameterize {
namespace {

TEST(GroundAtlas, CoversASquareAroundTheObjects) {
  // Objects in [-0.5, 0.5] x [0, 1] x [-0.5, 0.5]: largest side 1 m, ground_extent 4, so the
  // texture covers x in [-2, 2], z in [-2, 2]; u follows +X and v follows -Z.
  const TriangleMesh g = testing::ground_square(50.0f, 0.0f);
  const Atlas a = build_ground_atlas(g, {-0.5, 0.0, -0.5}, {0.5, 1.0, 0.5}, {.resolution = 128});
  ASSERT_EQ(a.width, 128u);
  ASSERT_EQ(a.height, 128u);
  EXPECT_DOUBLE_EQ(a.texels_per_metre, 32.0);
  EXPECT_EQ(a.stats.charts, 1u);
  EXPECT_EQ(a.stats.covered_texels, 128u * 128u);
  EXPECT_DOUBLE_EQ(a.stats.utilization, 1.0);
  EXPECT_NEAR(a.stats.density_ratio, 1.0, 1e-6);
  for (uint32_t y = 0; y < a.height; y += 9) {
    for (uint32_t x = 0; x < a.width; x += 7) {
      const TexelSample& s = a.samples[a.texel_sample[y * a.width + x]];
      EXPECT_EQ(s.kind, TexelKind::kCovered);
      EXPECT_NEAR(s.position.x, -2.0 + (x + 0.5) / 32.0, 1e-5);
      EXPECT_NEAR(s.position.y, 0.0, 1e-6);
      EXPECT_NEAR(s.position.z, 2.0 - (y + 0.5) / 32.0, 1e-5);
      EXPECT_EQ(s.frame.n, glm::vec3(0, 1, 0));
      EXPECT_EQ(s.frame.t, glm::vec3(1, 0, 0));
      EXPECT_EQ(s.frame.b, glm::vec3(0, 0, -1));
    }
  }
  // The ground's corners map linearly outside [0, 1]: the runtime clamps to the square's edge.
  for (size_t v = 0; v < a.mesh.vertex_count(); ++v) {
    const glm::vec3& p = a.mesh.positions[v];
    EXPECT_NEAR(a.atlas_uv[v].x, (p.x + 2.0) / 4.0, 1e-5);
    EXPECT_NEAR(a.atlas_uv[v].y, (-p.z + 2.0) / 4.0, 1e-5);
  }
  EXPECT_EQ(testing::bilinear_violations(a, /*clamp_to_edge=*/true), 0u);
  testing::expect_samples_on_surface(a, 50.0);
}

TEST(GroundAtlas, SquareMovesOntoTheGroundAtItsEdge) {
  const TriangleMesh g = testing::ground_square(10.0f, 0.5f);
  const Atlas a = build_ground_atlas(g, {9.0, 0.5, -0.5}, {10.0, 1.5, 0.5}, {.resolution = 64});
  // Side 4 centred at x = 9.5 would stick out; it moves to x in [6, 10].
  const TexelSample& first = a.samples[a.texel_sample[0]];
  const TexelSample& last = a.samples[a.texel_sample[a.width - 1]];
  EXPECT_NEAR(first.position.x, 6.0 + 0.5 / 16.0, 1e-5);
  EXPECT_NEAR(last.position.x, 10.0 - 0.5 / 16.0, 1e-5);
  EXPECT_NEAR(first.position.y, 0.5, 1e-6);
}

TEST(GroundAtlas, SceneAtlasFocusesTheGroundOnTheOtherMeshes) {
  TriangleMesh object = subdivide::subdivide_mesh(testing::icosahedron(), 2);  // radius ~0.7
  for (glm::vec3& p : object.positions) p += glm::vec3(3.0f, 0.7f, 0.0f);
  float lo = 1e9f, hi = -1e9f;
  for (const glm::vec3& p : object.positions) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  const std::vector<TriangleMesh> meshes = {object, testing::ground_square(50.0f, 0.0f)};
  const std::vector<Atlas> atlases =
      build_atlases(meshes, {.resolution = 64, .ground_extent = 3.0});
  ASSERT_EQ(atlases.size(), 2u);
  EXPECT_GT(atlases[0].stats.charts, 1u);
  const Atlas& ground = atlases[1];
  EXPECT_EQ(ground.stats.charts, 1u);
  const double side = 3.0 * (hi - lo);  // the sphere's sides are equal; y is as good as any
  EXPECT_NEAR(ground.texels_per_metre, 64.0 / side, 1e-3 * 64.0 / side);
  const TexelSample& corner = ground.samples[ground.texel_sample[0]];
  EXPECT_NEAR(corner.position.x, 3.0 - side / 2 + 0.5 / ground.texels_per_metre, 1e-3);
}

TEST(GroundAtlas, WithoutObjectsTheWholeGroundIsMapped) {
  const TriangleMesh g = testing::ground_square(50.0f, 0.0f);
  const Atlas a = build_ground_atlas(g, glm::dvec3(1.0), glm::dvec3(-1.0), {.resolution = 100});
  EXPECT_DOUBLE_EQ(a.texels_per_metre, 1.0);
  EXPECT_NEAR(a.samples.front().position.x, -49.5, 1e-4);
  EXPECT_NEAR(a.samples.back().position.x, 49.5, 1e-4);
}

TEST(GroundAtlas, RejectsANonPlanarGround) {
  TriangleMesh g = testing::ground_square(50.0f, 0.0f);
  g.positions[2].y = 1.0f;
  EXPECT_THROW(build_ground_atlas(g, {-1, 0, -1}, {1, 1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::pipeline::parameterize
