// Loop and Catmull-Clark limit surfaces against analytic limit masks, counts and symmetry.
#include "pipeline/subdivide/subdivide.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/subdivide/control_cage.h"
#include "tests/pipeline/subdivide/test_meshes.h"

namespace trillium::pipeline::subdivide {
namespace {

using testing::cube;
using testing::flat_grid;
using testing::icosahedron;
using testing::split_icosahedron;

glm::dvec3 d(const glm::vec3& v) {
  return glm::dvec3(v);
}

// The output vertex whose direction from the origin is closest to `dir`.
size_t vertex_towards(const TriangleMesh& m, const glm::dvec3& dir) {
  size_t best = 0;
  double best_cos = -2.0;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const double c = glm::dot(glm::normalize(d(m.positions[v])), glm::normalize(dir));
    if (c > best_cos) best_cos = c, best = v;
  }
  return best;
}

// Loop's limit mask at a smooth interior vertex of valence n (Loop 1987): the limit position is
// (1 - n chi) v + chi sum(neighbours), chi = 1 / (n + 3 / (8 beta)),
// beta = (5/8 - (3/8 + cos(2 pi / n) / 4)^2) / n.
double loop_limit_edge_weight(int n) {
  const double c = 0.375 + 0.25 * std::cos(2.0 * std::numbers::pi / n);
  const double beta = (0.625 - c * c) / n;
  return 1.0 / (n + 3.0 / (8.0 * beta));
}

// Largest angle (radians) between each vertex's limit normal and the finite-difference normal of
// the limit positions around it (area-weighted normal of its incident limit triangles).
double max_normal_deviation(const TriangleMesh& m) {
  std::vector<glm::dvec3> fd(m.vertex_count(), glm::dvec3(0.0));
  for (const glm::uvec3& t : m.triangles) {
    const glm::dvec3 n = glm::cross(d(m.positions[t[1]]) - d(m.positions[t[0]]),
                                    d(m.positions[t[2]]) - d(m.positions[t[0]]));
    for (int k = 0; k < 3; ++k) fd[t[k]] += n;
  }
  double worst = 0.0;
  for (size_t v = 0; v < m.vertex_count(); ++v) {
    const double c = glm::dot(glm::normalize(fd[v]), d(m.normals[v]));
    worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)));
  }
  return worst;
}

void expect_unit_normals(const TriangleMesh& m) {
  for (size_t v = 0; v < m.vertex_count(); ++v)
    ASSERT_NEAR(glm::length(d(m.normals[v])), 1.0, 1e-6) << "vertex " << v;
}

TEST(LoopSubdivision, IcosahedronCountsPerLevel) {
  const TriangleMesh ico = icosahedron();
  for (int s = 1; s <= 4; ++s) {
    SubdivisionReport::Entry e;
    const TriangleMesh m = subdivide_mesh(ico, s, &e);
    const size_t faces = 20u << (2 * s);
    // Closed genus-0 triangle mesh: V - E + F = 2 and E = 3F / 2, so V = F / 2 + 2.
    EXPECT_EQ(m.triangles.size(), faces) << "level " << s;
    EXPECT_EQ(m.vertex_count(), faces / 2 + 2) << "level " << s;
    EXPECT_EQ(e.scheme, "loop");
    EXPECT_EQ(e.faces_out, faces);
    EXPECT_EQ(e.cage_vertices, 12u);
    EXPECT_EQ(e.normal_fallbacks, 0u);
  }
}

TEST(LoopSubdivision, IcosahedronVertexLimitMatchesLoopMask) {
  // The limit of an original vertex v (|v| = 1) with its 5 neighbours at angle atan(2) is, by the
  // mask above, (1 - 5 chi) v + 5 chi cos(atan 2) v; it does not depend on the level.
  const double chi = loop_limit_edge_weight(5);
  const double radius = (1.0 - 5.0 * chi) + 5.0 * chi / std::sqrt(5.0);
  const TriangleMesh ico = icosahedron();
  for (int s = 1; s <= 3; ++s) {
    const TriangleMesh m = subdivide_mesh(ico, s);
    for (const glm::vec3& corner : ico.positions) {
      const size_t v = vertex_towards(m, d(corner));
      EXPECT_NEAR(glm::distance(d(m.positions[v]), radius * d(corner)), 0.0, 1e-6) << "level " << s;
      // By symmetry the limit normal is radial.
      EXPECT_GT(glm::dot(d(m.normals[v]), glm::normalize(d(corner))), 1.0 - 1e-6);
    }
  }
}

TEST(LoopSubdivision, LimitPointsOfALevelAreLimitPointsOfTheNext) {
  // Level-S vertices persist at level S+1 with the same limit: the surface does not depend on S.
  const TriangleMesh ico = icosahedron();
  const TriangleMesh coarse = subdivide_mesh(ico, 2);
  const TriangleMesh fine = subdivide_mesh(ico, 3);
  for (size_t v = 0; v < coarse.vertex_count(); ++v) {
    double nearest = 1e9;
    for (const glm::vec3& p : fine.positions)
      nearest = std::min(nearest, glm::distance(d(p), d(coarse.positions[v])));
    ASSERT_LT(nearest, 1e-6) << "level-2 vertex " << v;
  }
}

TEST(LoopSubdivision, IcosahedronLimitIsASmoothNearSphere) {
  // The limit surface lies inside the control hull (every limit point within the circumsphere)
  // and is round: the radius varies by little over the surface, and normals are near radial.
  const TriangleMesh m = subdivide_mesh(icosahedron(), 4);
  double rmin = 1e9, rmax = 0.0;
  for (const glm::vec3& p : m.positions) {
    rmin = std::min(rmin, glm::length(d(p)));
    rmax = std::max(rmax, glm::length(d(p)));
  }
  EXPECT_LT(rmax, 1.0);
  // Measured ratio 1.0117 (OpenSubdiv 3.5); a sphere within 2% is what "smooth and round" means
  // for a 12-vertex cage, and a wrong mask (e.g. interpolating) breaks it by far more.
  EXPECT_LT(rmax / rmin, 1.02);
  expect_unit_normals(m);
  for (size_t v = 0; v < m.vertex_count(); ++v)
    ASSERT_GT(glm::dot(d(m.normals[v]), glm::normalize(d(m.positions[v]))), 0.99) << v;
}

TEST(LoopSubdivision, LimitNormalsAgreeWithFiniteDifferences) {
  // The finite-difference normal (area-weighted normal of the incident limit triangles) converges
  // to the limit normal as O(h). The worst vertex (a regular one next to an extraordinary vertex)
  // measured 0.33, 0.21, 0.11, 0.055 degrees at levels 3..6: each level must shrink it by 0.7 or
  // better, and level 6 must be under 0.1 degrees.
  const TriangleMesh ico = icosahedron();
  double previous = 1e9;
  for (int s = 3; s <= 6; ++s) {
    const TriangleMesh m = subdivide_mesh(ico, s);
    expect_unit_normals(m);
    const double worst = max_normal_deviation(m);
    EXPECT_LT(worst, 0.7 * previous) << "level " << s;
    previous = worst;
  }
  EXPECT_LT(previous, 0.1 * std::numbers::pi / 180.0);
}

TEST(CatmullClarkSubdivision, CubeCountsAndQuadRecovery) {
  for (bool alternate : {false, true}) {
    const TriangleMesh c = cube(alternate);
    for (int s = 1; s <= 4; ++s) {
      SubdivisionReport::Entry e;
      const TriangleMesh m = subdivide_mesh(c, s, &e);
      const size_t quads = 6u << (2 * s);
      EXPECT_EQ(e.scheme, "catmull-clark");
      EXPECT_EQ(e.cage_faces, 6u);
      EXPECT_EQ(e.cage_polygons, 6u);
      EXPECT_EQ(m.triangles.size(), 2 * quads) << "level " << s;
      // Closed genus-0 quad mesh: E = 2F, so V = F + 2.
      EXPECT_EQ(m.vertex_count(), quads + 2) << "level " << s;
    }
  }
}

TEST(CatmullClarkSubdivision, CubeCornerAndFaceCentreLimits) {
  // Corner (valence 3) limit: (n^2 v + 4 sum(edge neighbours) + sum(diagonals)) / (n (n + 5)) =
  // (9 (1,1,1) + 4 (1,1,1) - (1,1,1)) / 24 = (1,1,1) / 2, normal (1,1,1) / sqrt 3 by symmetry.
  // Face centre: after one step it is a regular vertex (0,0,1) whose edge neighbours are the edge
  // points (0, +-3/4, 3/4), (+-3/4, 0, 3/4) and whose diagonals are the new corners 5/9
  // (+-1,+-1,1); the regular mask (16 v + 4 sum e + sum d) / 36 gives z = (16 + 12 + 20/9) / 36.
  const double face_z = (16.0 + 12.0 + 20.0 / 9.0) / 36.0;
  for (int s = 1; s <= 3; ++s) {
    const TriangleMesh m = subdivide_mesh(cube(), s);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 dir((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
      const size_t v = vertex_towards(m, dir);
      EXPECT_NEAR(glm::distance(d(m.positions[v]), 0.5 * dir), 0.0, 1e-6) << "level " << s;
      EXPECT_GT(glm::dot(d(m.normals[v]), glm::normalize(dir)), 1.0 - 1e-6);
    }
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {-1.0, 1.0}) {
        glm::dvec3 dir(0.0);
        dir[axis] = sign;
        const size_t v = vertex_towards(m, dir);
        EXPECT_NEAR(glm::distance(d(m.positions[v]), face_z * dir), 0.0, 1e-6);
        EXPECT_GT(glm::dot(d(m.normals[v]), dir), 1.0 - 1e-6);
      }
    }
    expect_unit_normals(m);
  }
}

TEST(CatmullClarkSubdivision, TrianglesAmongQuadsStayTriangles) {
  // A quad source with triangles: the cube with its +Z face replaced by a pyramid of four
  // triangles (each 3 quads at level 1).
  TriangleMesh m = cube();
  const uint32_t apex = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({0.0f, 0.0f, 2.0f});
  // Replace the +Z quad (triangles 2, 3: 4 5 6 7) by four triangles to the apex.
  m.triangles.erase(m.triangles.begin() + 2, m.triangles.begin() + 4);
  for (uint32_t k = 0; k < 4; ++k) {
    const uint32_t a = 4 + k, b = 4 + (k + 1) % 4;
    m.triangles.push_back({a, b, apex});
  }
  testing::compute_normals(m);
  // Without source faces, consecutive triangles sharing an edge pair up: the four apex triangles
  // become two quads (the documented guess).
  const ControlCage guessed = build_control_cage(m);
  EXPECT_EQ(guessed.polygon_count(), 7u);
  EXPECT_EQ(guessed.face_count(), 7u);
  // With the importer's source faces every apex triangle is its own face.
  for (uint32_t q = 0; q < 5; ++q) m.source_face.insert(m.source_face.end(), {q, q});
  for (uint32_t k = 0; k < 4; ++k) m.source_face.push_back(5 + k);
  const ControlCage exact = build_control_cage(m);
  EXPECT_EQ(exact.polygon_count(), 5u);
  EXPECT_EQ(exact.face_count(), 9u);
  SubdivisionReport::Entry e;
  const TriangleMesh out = subdivide_mesh(m, 2, &e);
  EXPECT_EQ(out.triangles.size(), 2u * 4u * (5u * 4u + 4u * 3u));
  EXPECT_TRUE(out.source_face.empty());
  expect_unit_normals(out);
}

// A pentagonal prism: two pentagon caps cut into fans of three triangles, five side quads.
TriangleMesh pentagonal_prism(bool mirrored) {
  TriangleMesh m;
  m.name = "prism";
  m.quads_source = true;
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < 5; ++k) {
      const float a = 2.0f * std::numbers::pi_v<float> * k / 5.0f;
      m.positions.push_back({std::cos(a), std::sin(a), z ? 1.0f : -1.0f});
    }
  uint32_t face = 0;
  // Bottom (seen from -Z: clockwise in xy) and top fans, each one source face.
  for (uint32_t i = 1; i + 1 < 5; ++i) {
    m.triangles.push_back({0, i + 1, i});
    m.source_face.push_back(face);
  }
  ++face;
  for (uint32_t i = 1; i + 1 < 5; ++i) {
    m.triangles.push_back({5, 5 + i, 5 + i + 1});
    m.source_face.push_back(face);
  }
  ++face;
  for (uint32_t k = 0; k < 5; ++k, ++face) {
    const uint32_t a = k, b = (k + 1) % 5, c = 5 + (k + 1) % 5, d = 5 + k;
    m.triangles.push_back({a, b, c});
    m.triangles.push_back({a, c, d});
    m.source_face.insert(m.source_face.end(), {face, face});
  }
  if (mirrored) {
    // As apply_transform leaves a mirrored mesh: x negated, every triangle reversed.
    for (glm::vec3& p : m.positions) p.x = -p.x;
    for (glm::uvec3& t : m.triangles) std::swap(t[1], t[2]);
  }
  testing::compute_normals(m);
  return m;
}

TEST(CatmullClarkSubdivision, PolygonsAreRebuiltFromTheirFans) {
  for (bool mirrored : {false, true}) {
    SCOPED_TRACE(mirrored ? "mirrored" : "as cut");
    const TriangleMesh m = pentagonal_prism(mirrored);
    const ControlCage cage = build_control_cage(m);
    ASSERT_EQ(cage.face_count(), 7u);
    EXPECT_EQ(cage.polygon_count(), 7u);
    EXPECT_EQ(std::count(cage.face_sizes.begin(), cage.face_sizes.end(), 5), 2);
    for (int s = 1; s <= 3; ++s) {
      const TriangleMesh out = subdivide_mesh(m, s);
      // Level 1 turns the 30 polygon corners into 30 quads; closed genus 0: V = F + 2.
      const size_t quads = 30u << (2 * (s - 1));
      EXPECT_EQ(out.triangles.size(), 2 * quads);
      EXPECT_EQ(out.vertex_count(), quads + 2);
      expect_unit_normals(out);
      // Outward normals (the prism is convex around the origin).
      for (size_t v = 0; v < out.vertex_count(); ++v)
        ASSERT_GT(glm::dot(d(out.normals[v]), d(out.positions[v])), 0.0) << v;
    }
  }
}

TEST(CatmullClarkSubdivision, SourceFacesThatAreNoDiscStayTriangles) {
  TriangleMesh m = cube();
  // Triangles 1 and 2 (halves of two different cube faces) share no edge: no polygon.
  m.source_face = {0, 1, 1, 2, 3, 3, 4, 4, 5, 5, 6, 6};
  const ControlCage cage = build_control_cage(m);
  EXPECT_EQ(cage.face_count(), 4u + 4u);
  EXPECT_EQ(cage.polygon_count(), 4u);
  m.source_face.pop_back();
  EXPECT_THROW(build_control_cage(m), std::invalid_argument);
}

TEST(Subdivision, FlatGridStaysFlatWithAffineUvs) {
  for (bool quads : {false, true}) {
    const TriangleMesh grid = flat_grid(6, 0.25f, quads);
    const TriangleMesh m = subdivide_mesh(grid, 3);
    ASSERT_EQ(m.uvs.size(), m.vertex_count());
    ASSERT_EQ(m.tangents.size(), m.vertex_count());
    for (size_t v = 0; v < m.vertex_count(); ++v) {
      const glm::vec3& p = m.positions[v];
      ASSERT_NEAR(p.y, 0.25f, 1e-6f) << v;
      ASSERT_NEAR(m.normals[v].y, 1.0f, 1e-6f) << v;
      // Subdivision reproduces affine functions, so the uvs stay (x, z) / 4 + (0.1, 0.2).
      ASSERT_NEAR(m.uvs[v].x, p.x / 4.0f + 0.1f, 1e-5f) << v;
      ASSERT_NEAR(m.uvs[v].y, p.z / 4.0f + 0.2f, 1e-5f) << v;
      ASSERT_NEAR(m.tangents[v].x, 1.0f, 1e-6f) << v;
      ASSERT_EQ(m.tangents[v].w, 1.0f) << v;
      ASSERT_GE(p.x, 0.0f);
      ASSERT_LE(p.x, 6.0f);
    }
    // EDGE_AND_CORNER: a boundary vertex with a single incident face is a corner and stays put.
    // Every grid corner is one in the quad cage; in the triangle cage (0, 0) and (6, 6) touch two
    // triangles and are smooth boundary points instead.
    std::vector<glm::vec3> corners = {glm::vec3(6, 0.25f, 0), glm::vec3(0, 0.25f, 6)};
    if (quads) corners.insert(corners.end(), {glm::vec3(0, 0.25f, 0), glm::vec3(6, 0.25f, 6)});
    for (const glm::vec3& corner : corners) {
      double nearest = 1e9;
      for (const glm::vec3& p : m.positions)
        nearest = std::min(nearest, static_cast<double>(glm::distance(p, corner)));
      EXPECT_LT(nearest, 1e-6) << corner.x << " " << corner.z << (quads ? " quads" : " triangles");
    }
  }
}

TEST(Subdivision, UvSeamsDoNotOpenTheSurface) {
  // Every face on its own vertices (uvs seamed everywhere): the positions are welded into one
  // cage, so the limit surface is the welded one and only the uvs stay split.
  const TriangleMesh welded = subdivide_mesh(icosahedron(), 3);
  SubdivisionReport::Entry e;
  const TriangleMesh seamed = subdivide_mesh(split_icosahedron(), 3, &e);
  EXPECT_EQ(e.cage_vertices, 12u);
  ASSERT_EQ(seamed.triangles.size(), welded.triangles.size());
  std::map<std::array<float, 3>, glm::vec3> normal_at;
  for (size_t v = 0; v < seamed.vertex_count(); ++v) {
    const glm::vec3& p = seamed.positions[v];
    double nearest = 1e9;
    for (const glm::vec3& q : welded.positions)
      nearest = std::min(nearest, static_cast<double>(glm::distance(p, q)));
    ASSERT_LT(nearest, 1e-6) << v;
    auto [it, inserted] = normal_at.try_emplace({p.x, p.y, p.z}, seamed.normals[v]);
    if (!inserted) {
      // Split copies of one vertex share position and normal bit for bit.
      ASSERT_EQ(it->second, seamed.normals[v]) << v;
    }
  }
  EXPECT_EQ(normal_at.size(), welded.vertex_count());
  EXPECT_GT(seamed.vertex_count(), welded.vertex_count());
  // Each original face keeps its uv island: uvs stay inside that face's uv triangle.
  for (const glm::uvec3& t : seamed.triangles) {
    const glm::vec2 c = (seamed.uvs[t[0]] + seamed.uvs[t[1]] + seamed.uvs[t[2]]) / 3.0f;
    const int island = static_cast<int>(std::floor(c.x / 0.05f));
    for (int k = 0; k < 3; ++k) {
      const glm::vec2 local = (seamed.uvs[t[k]] - glm::vec2(0.05f * island, 0.0f)) / 0.05f;
      ASSERT_GE(local.x, -1e-4f);
      ASSERT_GE(local.y, -1e-4f);
      ASSERT_LE(local.x + local.y, 1.0f + 1e-4f);
    }
  }
}

TEST(Subdivision, OnlyMeshesThatAskAreSubdivided) {
  std::vector<TriangleMesh> meshes = {icosahedron(), cube(), flat_grid(2, 0.0f, false)};
  meshes[0].subdivision = 2;
  meshes[1].subdivision = 0;
  meshes[2].is_ground = true;
  SubdivisionReport report = subdivide_meshes(meshes);
  ASSERT_EQ(report.entries.size(), 3u);
  EXPECT_EQ(report.entries[0].scheme, "loop");
  EXPECT_EQ(meshes[0].triangles.size(), 320u);
  EXPECT_EQ(meshes[0].subdivision, 0);
  EXPECT_EQ(report.entries[1].scheme, "none");
  EXPECT_EQ(meshes[1].triangles.size(), 12u);
  EXPECT_EQ(report.entries[2].scheme, "none");
  EXPECT_NE(report.summary().find("icosahedron: loop x2: 12 v / 20 f -> 162 v / 320 f"),
            std::string::npos)
      << report.summary();

  // --subdiv 1 applies to every mesh but the ground.
  report = subdivide_meshes(meshes, {.levels_override = 1});
  EXPECT_EQ(meshes[0].triangles.size(), 1280u);
  EXPECT_EQ(meshes[1].triangles.size(), 48u);
  EXPECT_EQ(meshes[2].triangles.size(), 8u);
  EXPECT_EQ(report.entries[2].scheme, "none");
}

TEST(Subdivision, RejectsInvalidInputWithTheMeshAndFace) {
  const TriangleMesh ico = icosahedron();
  EXPECT_THROW(subdivide_mesh(ico, 0), std::invalid_argument);
  EXPECT_THROW(subdivide_mesh(ico, kMaxLevels + 1), std::invalid_argument);
  TriangleMesh bad = ico;
  bad.triangles[7][1] = 99;
  try {
    subdivide_mesh(bad, 1);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("icosahedron: face 7"), std::string::npos) << e.what();
  }
  TriangleMesh no_uvs = ico;
  no_uvs.uvs.resize(3);
  EXPECT_THROW(subdivide_mesh(no_uvs, 1), std::invalid_argument);
}

TEST(Subdivision, TheCageWeldsNearCopiesAndDropsWhatCollapses) {
  // Vertex 5 moved onto vertex 0 (within the weld tolerance): the edge 0-5 collapses, its two
  // faces are dropped and reported, and the rest is a valid closed cage of 11 vertices.
  TriangleMesh m = icosahedron();
  m.positions[5] = m.positions[0] + glm::vec3(1e-7f, 0.0f, 0.0f);
  SubdivisionReport::Entry e;
  const TriangleMesh out = subdivide_mesh(m, 2, &e);
  EXPECT_EQ(e.cage_vertices, 11u);
  EXPECT_EQ(e.collapsed_faces, 2u);
  EXPECT_EQ(out.triangles.size(), 18u * 16u);
  EXPECT_EQ(out.vertex_count(), 18u * 16u / 2u + 2u);
  expect_unit_normals(out);
}

}  // namespace
}  // namespace trillium::pipeline::subdivide
