// The atlas contract (atlas.h) on analytic meshes, checked by brute force from the float uvs.
#include "pipeline/parameterize/atlas.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/geometric.hpp>

#include "pipeline/subdivide/subdivide.h"
#include "tests/pipeline/parameterize/atlas_checks.h"
#include "tests/pipeline/parameterize/test_meshes.h"

namespace trillium::pipeline::parameterize {
namespace {

using testing::bilinear_violations;
using testing::texel_triangle;

TriangleMesh sphere(int levels) {
  TriangleMesh m = subdivide::subdivide_mesh(testing::icosahedron(), levels);
  m.name = "sphere";
  return m;
}

// Everything atlas.h promises, on one atlas.
void expect_contract(const Atlas& a, const TriangleMesh& input, double scale,
                     double max_ratio = AtlasOptions{}.max_density_ratio) {
  ASSERT_EQ(a.mesh.triangles.size(), input.triangles.size());
  ASSERT_EQ(a.texel_sample.size(), static_cast<size_t>(a.width) * a.height);
  EXPECT_EQ(bilinear_violations(a), 0u);
  testing::expect_covered_matches_faces(a);
  testing::expect_samples_on_surface(a, scale);
  testing::expect_gutter_samples_clamp_to_chart(a);
  const double sampled = testing::density_ratio(a);
  EXPECT_LE(a.stats.density_ratio, max_ratio + 1e-6);
  EXPECT_LE(sampled, a.stats.density_ratio * (1.0 + 1e-6));
  EXPECT_GT(sampled, a.stats.density_ratio * 0.98);  // 16 directions see all but ~1% of it
  // The texel holding each face's centroid belongs to the face's chart, sub-texel faces too.
  for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
    const auto t = texel_triangle(a, f);
    const glm::dvec2 c = (t[0] + t[1] + t[2]) / 3.0;
    ASSERT_EQ(testing::chart_at(a, glm::ivec2(std::floor(c.x), std::floor(c.y))), a.face_chart[f])
        << "face " << f;
  }
  // Statistics agree with the texels.
  size_t covered = 0, gutter = 0;
  std::set<uint32_t> faces_with_centre;
  for (const TexelSample& s : a.samples) {
    if (s.kind == TexelKind::kCovered) {
      ++covered;
      faces_with_centre.insert(s.face);
    } else {
      ASSERT_EQ(s.kind, TexelKind::kGutter);
      ++gutter;
    }
  }
  EXPECT_EQ(a.stats.covered_texels, covered);
  EXPECT_EQ(a.stats.gutter_texels, gutter);
  EXPECT_EQ(a.stats.faces_with_covered_texel, faces_with_centre.size());
  EXPECT_DOUBLE_EQ(a.stats.utilization, static_cast<double>(covered) / a.texel_sample.size());
  EXPECT_EQ(a.stats.charts, a.charts.size());
  // Frame tangents: constant per chart, perpendicular to its axis, never parallel to a normal.
  for (size_t v = 0; v < a.mesh.vertex_count(); ++v) {
    EXPECT_LE(std::abs(glm::dot(a.frame_tangent[v], a.mesh.normals[v])),
              a.stats.max_tangent_alignment + 1e-6);
  }
  EXPECT_LT(a.stats.max_tangent_alignment, 0.95);
  for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
    const Chart& c = a.charts[a.face_chart[f]];
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(a.frame_tangent[a.mesh.triangles[f][k]], c.frame_tangent) << "face " << f;
    EXPECT_NEAR(glm::dot(c.frame_tangent, c.axis), 0.0f, 1e-6f);
  }
}

TEST(Atlas, CubeFacesAreSixUndistortedCharts) {
  const TriangleMesh cube = testing::cube();
  const Atlas a = build_atlas(cube, {.resolution = 64});
  EXPECT_EQ(a.stats.charts, 6u);
  EXPECT_NEAR(a.stats.density_ratio, 1.0, 1e-4);
  EXPECT_EQ(a.mesh.vertex_count(), 24u);  // each corner in three charts
  for (const Chart& c : a.charts) {
    EXPECT_EQ(c.faces, 2u);
    EXPECT_NEAR(c.area, 4.0, 1e-9);
  }
  for (size_t f = 0; f < cube.triangles.size(); ++f) {
    const glm::vec3 n = glm::normalize(
        glm::cross(cube.positions[cube.triangles[f][1]] - cube.positions[cube.triangles[f][0]],
                   cube.positions[cube.triangles[f][2]] - cube.positions[cube.triangles[f][0]]));
    EXPECT_NEAR(glm::dot(a.charts[a.face_chart[f]].axis, n), 1.0f, 1e-6f) << f;
  }
  expect_contract(a, cube, 2.0);
}

TEST(Atlas, SphereHoldsTheContract) {
  const TriangleMesh m = sphere(3);
  for (int res : {128, 256}) {
    SCOPED_TRACE(res);
    const Atlas a = build_atlas(m, {.resolution = res});
    EXPECT_EQ(a.width, static_cast<uint32_t>(res));
    expect_contract(a, m, 1.0);
    EXPECT_GE(a.stats.utilization, 0.5);
  }
}

TEST(Atlas, TorusHoldsTheContract) {
  const TriangleMesh m = testing::torus(1.0, 0.35, 64, 32);
  const Atlas a = build_atlas(m, {.resolution = 256});
  expect_contract(a, m, 2.7);
  EXPECT_GE(a.stats.utilization, 0.5);
}

TEST(Atlas, SubTexelFacesStillReadOnlyTheirChart) {
  // 20,480 faces in 64 x 64 texels: most faces hold no texel centre and are reported as such,
  // but every lookup on them still reads their own chart.
  const TriangleMesh m = sphere(5);
  const Atlas a = build_atlas(m, {.resolution = 64});
  EXPECT_LT(a.stats.faces_with_covered_texel, m.triangles.size() / 2);
  EXPECT_EQ(a.stats.faces, m.triangles.size());
  expect_contract(a, m, 1.0);
}

TEST(Atlas, FacesKeepTheirIndexAndVerticesSplitOncePerChart) {
  TriangleMesh m = testing::flat_grid(8, 0.0f, false);  // has uvs and tangents
  // Bend it into a half-pipe so that it needs several charts.
  for (glm::vec3& p : m.positions) {
    const float a = p.x / 8.0f * 3.14159265f;
    p = glm::vec3(-std::cos(a), std::sin(a), p.z / 8.0f * 3.0f);
  }
  testing::compute_normals(m);
  const Atlas a = build_atlas(m, {.resolution = 128});
  ASSERT_GT(a.stats.charts, 1u);
  std::set<std::pair<uint32_t, uint32_t>> pairs;
  for (size_t f = 0; f < m.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = a.mesh.triangles[f][k];
      ASSERT_EQ(a.source_vertex[v], m.triangles[f][k]) << "face " << f;
      pairs.insert({a.source_vertex[v], a.face_chart[f]});
    }
  }
  EXPECT_EQ(pairs.size(), a.mesh.vertex_count());
  for (size_t v = 0; v < a.mesh.vertex_count(); ++v) {
    const uint32_t s = a.source_vertex[v];
    EXPECT_EQ(a.mesh.positions[v], m.positions[s]);
    EXPECT_EQ(a.mesh.normals[v], m.normals[s]);
    EXPECT_EQ(a.mesh.uvs[v], m.uvs[s]);
    EXPECT_EQ(a.mesh.tangents[v], m.tangents[s]);
  }
  expect_contract(a, m, 3.0);
}

TEST(Atlas, CreviceWallsNeverShareATexel) {
  // The groove's lips face up 0.006 m apart in the plane but 0.4 m apart over the surface; the
  // texels are about 0.01 m. Faces of the two lips (away from the groove's ends) must never be
  // read by one lookup. The control run without the contact test shows the check can fail.
  const TriangleMesh m = testing::grooved_plate(0.2, 0.003, 100);
  auto lip = [&](const Atlas& a, size_t f) {
    glm::vec3 c(0.0f);
    for (int k = 0; k < 3; ++k) c += a.mesh.positions[a.mesh.triangles[f][k]] / 3.0f;
    if (std::abs(c.z) > 0.25f || c.y < -1e-6f) return 0;
    return c.x < -0.003f ? -1 : c.x > 0.003f ? 1 : 0;
  };
  auto shared_texels = [&](const Atlas& a) {
    std::map<size_t, int> side_of;
    size_t shared = 0;
    const std::vector<glm::dvec3> probes = testing::probe_points(4);
    for (size_t f = 0; f < a.mesh.triangles.size(); ++f) {
      const int side = lip(a, f);
      if (side == 0) continue;
      const auto t = texel_triangle(a, f);
      for (const glm::dvec3& w : probes) {
        for (glm::ivec2 q : testing::bilinear_texels(w.x * t[0] + w.y * t[1] + w.z * t[2])) {
          const size_t k = static_cast<size_t>(q.y) * a.width + q.x;
          auto [it, inserted] = side_of.try_emplace(k, side);
          if (!inserted && it->second != side && it->second != 2) {
            it->second = 2;
            ++shared;
          }
        }
      }
    }
    return shared;
  };
  const Atlas a = build_atlas(m, {.resolution = 128});
  EXPECT_EQ(shared_texels(a), 0u);
  expect_contract(a, m, 1.0);
  const Atlas control = build_atlas(m, {.resolution = 128, .contact_margin_texels = 0.0});
  EXPECT_GT(shared_texels(control), 10u);
}

TEST(Atlas, DensityTargetSizesTheAtlas) {
  const TriangleMesh m = sphere(3);  // radius about 0.7 m
  const Atlas a = build_atlas(m, {.texels_per_metre = 150.0});
  EXPECT_EQ(a.texels_per_metre, 150.0);
  EXPECT_EQ(a.width, a.height);
  EXPECT_EQ(a.width % 4, 0u);
  // Directions in a chart plane keep the full density; foreshortened ones have less.
  EXPECT_NEAR(a.stats.density_max, 150.0, 0.05);
  EXPECT_GE(a.stats.density_min, 150.0 / 1.9 - 0.05);
  // The area needs at least this many texels; packing makes it a little more.
  const double area = 4.0 * 3.14159265 * 0.7 * 0.7;
  EXPECT_GT(a.width * a.height, area * 150.0 * 150.0 / 1.9);
  EXPECT_LT(a.width * a.height, area * 150.0 * 150.0 * 1.5);
  expect_contract(a, m, 1.0);
}

bool same(const Atlas& a, const Atlas& b) {
  if (a.width != b.width || a.height != b.height || a.texels_per_metre != b.texels_per_metre ||
      a.mesh.positions != b.mesh.positions || a.mesh.triangles != b.mesh.triangles ||
      a.source_vertex != b.source_vertex || a.atlas_uv != b.atlas_uv ||
      a.frame_tangent != b.frame_tangent || a.face_chart != b.face_chart ||
      a.texel_sample != b.texel_sample || a.samples.size() != b.samples.size())
    return false;
  for (size_t i = 0; i < a.samples.size(); ++i) {
    const TexelSample &s = a.samples[i], &t = b.samples[i];
    if (s.texel != t.texel || s.chart != t.chart || s.face != t.face || s.kind != t.kind ||
        s.barycentric != t.barycentric || s.position != t.position ||
        s.geometric_normal != t.geometric_normal || s.frame.t != t.frame.t ||
        s.frame.b != t.frame.b || s.frame.n != t.frame.n)
      return false;
  }
  return true;
}

TEST(Atlas, SameResultForAnyThreadCount) {
  // Allow more workers than this machine's cores, so that 5 threads really are 5.
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const TriangleMesh m = testing::torus(1.0, 0.35, 64, 32);
  const Atlas one = build_atlas(m, {.resolution = 256, .threads = 1});
  for (int threads : {2, 5}) {
    const Atlas many = build_atlas(m, {.resolution = 256, .threads = threads});
    EXPECT_TRUE(same(one, many)) << threads << " threads";
  }
}

TEST(Atlas, RejectsInvalidInput) {
  TriangleMesh m = testing::cube();
  m.positions[2] = m.positions[1];  // triangle 0 (0 3 2, 0 2 1) loses its area
  try {
    build_atlas(m);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cube: face"), std::string::npos) << e.what();
  }
  TriangleMesh bad_index = testing::cube();
  bad_index.triangles[3][2] = 100;
  EXPECT_THROW(build_atlas(bad_index), std::invalid_argument);
  EXPECT_THROW(build_atlas(testing::cube(), {.max_density_ratio = 2.5}), std::invalid_argument);
  // 8 x 8 texels cannot hold 20 separate cubes' 120 charts (each needs 2 x 2 at least).
  TriangleMesh cubes;
  cubes.name = "cubes";
  for (int i = 0; i < 20; ++i) {
    const TriangleMesh c = testing::cube();
    const uint32_t base = static_cast<uint32_t>(cubes.positions.size());
    for (const glm::vec3& p : c.positions) cubes.positions.push_back(p + glm::vec3(3.0f * i, 0, 0));
    cubes.normals.insert(cubes.normals.end(), c.normals.begin(), c.normals.end());
    for (const glm::uvec3& t : c.triangles) cubes.triangles.push_back(t + base);
  }
  try {
    build_atlas(cubes, {.resolution = 8});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cubes: a 8x8 atlas cannot hold its 120 charts"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(build_atlas(cubes, {.resolution = 32}).stats.charts, 120u);
}

}  // namespace
}  // namespace trillium::pipeline::parameterize
