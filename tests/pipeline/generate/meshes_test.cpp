// The procedural meshes: counts, geometry (on the sphere, outward and counter-clockwise, closed),
// and the PLY writer's round trip through pipeline/import.
#include <cmath>
#include <map>
#include <utility>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/generate/meshes.h"
#include "pipeline/generate/ply_writer.h"
#include "pipeline/import/scene_import.h"
#include "tests/pipeline/generate/test_util.h"

namespace trillium::generate {
namespace {

using pipeline::TriangleMesh;

glm::dvec3 P(const TriangleMesh& m, uint32_t i) {
  return glm::dvec3(m.positions[i]);
}

// Every directed edge appears once and its reverse once: a closed, consistently oriented surface.
void expect_closed_and_oriented(const TriangleMesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  for (const glm::uvec3& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1) << "edge " << e.first << "-" << e.second;
    const auto rev = edges.find({e.second, e.first});
    ASSERT_NE(rev, edges.end()) << "boundary edge " << e.first << "-" << e.second;
  }
}

TEST(Sphere, SmoothCountsAndGeometry) {
  const glm::dvec3 c{0.5, -1.0, 2.0};
  for (int s = 0; s <= 4; ++s) {
    const TriangleMesh m = make_sphere(c, 2.0, s, Shading::kSmooth);
    const size_t four_s = size_t(1) << (2 * s);
    EXPECT_EQ(m.vertex_count(), 10 * four_s + 2) << "s = " << s;
    EXPECT_EQ(m.triangles.size(), 20 * four_s) << "s = " << s;
    ASSERT_EQ(m.normals.size(), m.vertex_count());
    EXPECT_TRUE(m.uvs.empty());
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      const glm::dvec3 r = P(m, uint32_t(i)) - c;
      EXPECT_NEAR(glm::length(r), 2.0, 2e-6);
      EXPECT_NEAR(glm::dot(glm::dvec3(m.normals[i]), r / 2.0), 1.0, 1e-6);
    }
    for (const glm::uvec3& t : m.triangles) {
      const glm::dvec3 a = P(m, t[0]), b = P(m, t[1]), d = P(m, t[2]);
      EXPECT_GT(glm::dot(glm::cross(b - a, d - a), (a + b + d) / 3.0 - c), 0.0)
          << "a face is not counter-clockwise seen from outside";
    }
    expect_closed_and_oriented(m);
    // Euler characteristic of a sphere.
    EXPECT_EQ(int64_t(m.vertex_count()) - int64_t(m.triangles.size()) * 3 / 2 +
                  int64_t(m.triangles.size()),
              2);
  }
}

TEST(Sphere, FacetedNormalsAreTheFaceNormals) {
  const TriangleMesh m = make_sphere({0, 0, 0}, 1.0, 2, Shading::kFaceted);
  EXPECT_EQ(m.vertex_count(), 3u * 320u);
  EXPECT_EQ(m.triangles.size(), 320u);
  for (const glm::uvec3& t : m.triangles) {
    const glm::vec3 a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(m.normals[t[k]], n), 1.0f - 1e-6f);
    EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0.0f);
  }
}

TEST(Box, CountsNormalsAndArea) {
  const glm::dvec3 c{1, 2, 3}, h{0.5, 1.0, 1.5};
  const TriangleMesh m = make_box(c, h);
  EXPECT_EQ(m.vertex_count(), 24u);
  EXPECT_EQ(m.triangles.size(), 12u);
  double area = 0.0;
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 a = P(m, t[0]), b = P(m, t[1]), d = P(m, t[2]);
    const glm::dvec3 cr = glm::cross(b - a, d - a);
    area += 0.5 * glm::length(cr);
    const glm::dvec3 n(m.normals[t[0]]);
    EXPECT_NEAR(glm::dot(glm::normalize(cr), n), 1.0, 1e-9) << "winding disagrees with normal";
    EXPECT_GT(glm::dot(n, (a + b + d) / 3.0 - c), 0.0) << "normal points inwards";
    // The face lies on the box's side the normal names.
    for (int k = 0; k < 3; ++k)
      if (n[k] != 0.0) {
        EXPECT_NEAR(a[k], c[k] + n[k] * h[k], 1e-6);
      }
  }
  EXPECT_NEAR(area, 8.0 * (h.x * h.y + h.y * h.z + h.z * h.x), 1e-5);
  for (size_t i = 0; i < m.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::abs(P(m, uint32_t(i))[k] - c[k]), h[k], 1e-6);
}

TEST(Meshes, RejectInvalidParameters) {
  EXPECT_THROW(make_sphere({0, 0, 0}, 0.0, 1, Shading::kSmooth), std::invalid_argument);
  EXPECT_THROW(make_sphere({0, 0, 0}, 1.0, -1, Shading::kSmooth), std::invalid_argument);
  EXPECT_THROW(make_sphere({0, 0, 0}, 1.0, 9, Shading::kSmooth), std::invalid_argument);
  EXPECT_THROW(make_box({0, 0, 0}, {1, 0, 1}), std::invalid_argument);
}

TEST(PlyWriter, RoundTripsThroughTheImporter) {
  testing::TempDir dir;
  TriangleMesh m = make_sphere({0.25, 0.5, -0.75}, 0.8, 2, Shading::kSmooth);
  for (const glm::vec3& p : m.positions) m.uvs.emplace_back(p.x * 0.37f + 0.5f, p.z * 0.11f);
  write_ply(dir / "s.ply", m, {"a comment"});
  const TriangleMesh r = pipeline::read_mesh_file(dir / "s.ply");
  ASSERT_EQ(r.vertex_count(), m.vertex_count());
  ASSERT_EQ(r.triangles.size(), m.triangles.size());
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    EXPECT_EQ(r.positions[i], m.positions[i]);
    EXPECT_EQ(r.normals[i], m.normals[i]);
    EXPECT_NEAR(r.uvs[i].x, m.uvs[i].x, 0.0f);
    EXPECT_NEAR(r.uvs[i].y, m.uvs[i].y, 1e-7f);  // stored v-up: 1 - (1 - v) rounds
  }
  for (size_t t = 0; t < m.triangles.size(); ++t) EXPECT_EQ(r.triangles[t], m.triangles[t]);
  EXPECT_NE(testing::slurp(dir / "s.ply").find("comment a comment\n"), std::string::npos);
  EXPECT_THROW(write_ply(dir / "bad.ply", m, {"two\nlines"}), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.ply"));
}

}  // namespace
}  // namespace trillium::generate
