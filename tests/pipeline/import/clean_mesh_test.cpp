// clean_mesh on constructed meshes whose answers are known: welding counts and tolerances,
// zero-area and duplicate faces, unreferenced vertices, generated and repaired normals.
#include <cmath>
#include <limits>

#include "tests/pipeline/import/import_test_util.h"

namespace trillium::pipeline {
namespace {

using testing::error_of;

// A unit square in z = 0 as two triangles with unshared vertices (a "triangle soup").
TriangleMesh soup_square() {
  TriangleMesh m;
  m.name = "square";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  return m;
}

TEST(CleanMesh, WeldsSharedCornersAndGeneratesNormals) {
  TriangleMesh m = soup_square();
  ImportReport::Entry e;
  clean_mesh(m, e);
  EXPECT_EQ(e.vertices_in, 6u);
  EXPECT_EQ(e.vertices_out, 4u);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(e.faces_in, 2u);
  EXPECT_EQ(e.faces_out, 2u);
  EXPECT_TRUE(e.normals_generated);
  EXPECT_EQ(e.mesh, "square");
  // Welded vertices keep the first occurrence's place: 0, 1, 2, then 5.
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
  for (const glm::vec3& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));
}

TEST(CleanMesh, WeldToleranceIsRelativeToTheBoundingBox) {
  for (float scale : {1e-3f, 1.0f, 1e3f}) {
    TriangleMesh m = soup_square();
    for (glm::vec3& p : m.positions) p *= scale;
    m.positions[3].x += 1e-8f * scale;  // 1e-8 of the size: welded
    m.positions[4].y += 1e-4f * scale;  // 1e-4 of the size: kept apart
    ImportReport::Entry e;
    clean_mesh(m, e);
    EXPECT_EQ(e.vertices_out, 5u) << scale;
  }
}

TEST(CleanMesh, DifferentNormalsOrUvsAreNotWelded) {
  TriangleMesh m = soup_square();
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1},
               {0, 0, 1}, {0, 1, 0}, {0, 0, 1}};  // a crease at vertex 4
  ImportReport::Entry e;
  clean_mesh(m, e);
  EXPECT_EQ(e.vertices_out, 5u);
  EXPECT_FALSE(e.normals_generated);
  EXPECT_EQ(e.normals_repaired, 0u);
  m = soup_square();
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0.5f, 0}, {1, 1}, {0, 1}};  // a seam at vertex 3
  clean_mesh(m, e = {});
  EXPECT_EQ(e.vertices_out, 5u);
}

TEST(CleanMesh, DropsZeroAreaDuplicateFacesAndUnusedVertices) {
  TriangleMesh m;
  m.name = "junk";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 5, 5}, {0, 0, 1}};
  m.triangles = {
      {0, 1, 2},  // kept
      {0, 1, 3},  // collinear: zero area
      {1, 1, 2},  // repeated index
      {1, 2, 0},  // the first face again, rotated
      {0, 2, 1},  // the first face reversed
      {0, 1, 5},  // kept
  };
  m.source_face = {0, 1, 2, 3, 4, 5};
  ImportReport::Entry e;
  clean_mesh(m, e);
  EXPECT_EQ(e.degenerate_faces, 2u);
  EXPECT_EQ(e.duplicate_faces, 2u);
  EXPECT_EQ(e.faces_out, 2u);
  // Vertices 3 (only in the dropped face) and 4 (in none) go.
  EXPECT_EQ(e.vertices_out, 4u);
  EXPECT_EQ(m.positions[3], glm::vec3(0, 0, 1));
  EXPECT_EQ(m.triangles[1], glm::uvec3(0, 1, 3));
  EXPECT_EQ(m.source_face, (std::vector<uint32_t>{0, 5}));
}

TEST(CleanMesh, GeneratedNormalsAreAreaWeighted) {
  // Vertex 0 is shared by a big face in z = 0 (area 2) and a small face in x = 0 (area 0.5).
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, -1}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};
  ImportReport::Entry e;
  clean_mesh(m, e);
  // Brute force: sum of (area * unit normal) = 2 (0, 0, 1) + 0.5 (1, 0, 0).
  const glm::vec3 expected = glm::normalize(glm::vec3(0.5f, 0, 2));
  EXPECT_LT(glm::length(m.normals[0] - expected), 1e-6f);
  EXPECT_LT(glm::length(m.normals[1] - glm::vec3(0, 0, 1)), 1e-6f);
  EXPECT_LT(glm::length(m.normals[3] - glm::vec3(1, 0, 0)), 1e-6f);
}

TEST(CleanMesh, RepairsInvalidNormalsAndNormalisesTheRest) {
  TriangleMesh m = soup_square();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  m.normals = {{0, 0, 3}, {0, 0, 0}, {nan, 0, 1}, {0, 0, 3}, {nan, 0, 1}, {0, 0, 1}};
  ImportReport::Entry e;
  clean_mesh(m, e);
  // Vertices 2 and 4 share a position and an invalid normal (no normal to tell them apart), so
  // they weld: 4 vertices, of which 1 and 2 have invalid normals.
  EXPECT_EQ(e.vertices_out, 4u);
  EXPECT_EQ(e.normals_repaired, 2u);
  for (const glm::vec3& n : m.normals) EXPECT_LT(glm::length(n - glm::vec3(0, 0, 1)), 1e-6f);
}

TEST(CleanMesh, NothingLeftIsAnErrorNamingTheMesh) {
  TriangleMesh m;
  m.name = "flat.off";
  m.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  m.triangles = {{0, 1, 2}};
  ImportReport::Entry e;
  EXPECT_EQ(error_of([&] { clean_mesh(m, e); }),
            "flat.off: the mesh is empty: no face is left after dropping 1 zero-area and 0 "
            "duplicate faces");
  m.triangles = {{0, 1, 7}};
  EXPECT_EQ(error_of([&] { clean_mesh(m, e); }),
            "flat.off: face 0: vertex index 7 out of range (3 vertices)");
}

}  // namespace
}  // namespace trillium::pipeline
