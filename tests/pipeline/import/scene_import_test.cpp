// import_scene: the golden scenes, scene transforms (a unit cube scaled, rotated and translated
// lands where the transform says, normals stay unit and right), mirroring, the ground plane,
// materials and the report.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "format/image/image.h"
#include "tests/pipeline/import/import_test_util.h"

namespace trillium::pipeline {
namespace {

using testing::error_of;
using SceneImport = testing::Scratch;

// The unit cube [0, 1]^3 with one normal per face (so corners are split per face) and quads.
const char* kCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "vn 1 0 0\nvn -1 0 0\nvn 0 1 0\nvn 0 -1 0\nvn 0 0 1\nvn 0 0 -1\n"
    "f 2//1 3//1 7//1 6//1\nf 1//2 5//2 8//2 4//2\nf 4//3 8//3 7//3 3//3\n"
    "f 1//4 2//4 6//4 5//4\nf 5//5 6//5 7//5 8//5\nf 1//6 4//6 3//6 2//6\n";

TEST_F(SceneImport, GoldenScenesImport) {
  const std::filesystem::path golden =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden";
  for (const char* name : {"bunny-forest", "sphere-sun"}) {
    const LoadedScene ls = import_scene(scene::load_scene(golden / name / "scene.json"));
    ASSERT_EQ(ls.meshes.size(), 2u) << name;
    EXPECT_FALSE(ls.meshes[0].is_ground);
    EXPECT_TRUE(ls.meshes[1].is_ground);
    ASSERT_EQ(ls.materials.size(), 2u);
    EXPECT_EQ(ls.materials[ls.meshes[0].material].desc.name, "m");
    EXPECT_EQ(ls.materials[ls.meshes[1].material].desc.name, "g");
    // The golden meshes are clean already, with their own normals: nothing changes.
    const ImportReport::Entry& e = ls.report.entries[0];
    EXPECT_EQ(e.vertices_in, e.vertices_out) << name;
    EXPECT_EQ(e.faces_in, e.faces_out) << name;
    EXPECT_FALSE(e.normals_generated);
    EXPECT_EQ(e.normals_repaired, 0u);
    EXPECT_EQ(ls.report.entries[1].mesh, "ground");
    EXPECT_NE(ls.report.summary().find("mesh.ply: "), std::string::npos) << ls.report.summary();
  }
}

TEST_F(SceneImport, CubeTransformLandsWhereExpected) {
  write("cube.obj", kCubeObj);
  write("scene.json", R"({"meshes": [{"file": "cube.obj", "material": "m",
      "transform": {"scale": 2, "rotate_deg": [0, 90, 0], "translate": [1, 2, 3]}}],
      "materials": {"m": {"type": "lambert"}}, "environment": {"constant": [1, 1, 1]}})");
  const LoadedScene ls = import_scene(scene::load_scene(dir_ / "scene.json"));
  ASSERT_EQ(ls.meshes.size(), 1u);
  const TriangleMesh& m = ls.meshes[0];
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_TRUE(m.quads_source);
  // Scaled to [0, 2]^3, turned +90 degrees about +Y ((x, z) -> (z, -x)), moved by (1, 2, 3):
  // x in [1, 3], y in [2, 4], z in [1, 3]; the corner (1, 0, 0) goes to (1, 2, 1).
  glm::vec3 lo(1e9f), hi(-1e9f);
  bool corner = false;
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
    corner = corner || glm::length(p - glm::vec3(1, 2, 1)) < 1e-5f;
  }
  EXPECT_LT(glm::length(lo - glm::vec3(1, 2, 1)), 1e-5f);
  EXPECT_LT(glm::length(hi - glm::vec3(3, 4, 3)), 1e-5f);
  EXPECT_TRUE(corner);
  // Normals: unit, the rotated face normals (+X -> -Z), and on the side the winding says.
  const glm::dmat4 r = glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(0, 1, 0));
  const glm::vec3 px = glm::vec3(r * glm::dvec4(1, 0, 0, 0));
  EXPECT_LT(glm::length(px - glm::vec3(0, 0, -1)), 1e-6f);
  int facing_minus_z = 0;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    const glm::vec3 fn = testing::face_normal(m, t);
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 n = m.normals[m.triangles[t][k]];
      EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
      EXPECT_GT(glm::dot(n, fn), 0.9999f) << "triangle " << t;
    }
    facing_minus_z += glm::length(fn - glm::vec3(0, 0, -1)) < 1e-5f;
  }
  EXPECT_EQ(facing_minus_z, 2);  // the +X face's two triangles (the -Z face now faces -X)
}

TEST(ApplyTransform, MirroringKeepsWindingAndHandedness) {
  TriangleMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals.assign(3, glm::vec3(0, 0, 1));
  m.tangents.assign(3, glm::vec4(1, 0, 0, 1));
  m.triangles = {{0, 1, 2}};
  // Non-uniform mirror: x -> -2x, z -> 3z.
  apply_transform(m, glm::scale(glm::dmat4(1.0), glm::dvec3(-2, 1, 3)));
  EXPECT_EQ(m.positions[1], glm::vec3(-2, 0, 0));
  EXPECT_EQ(m.triangles[0], glm::uvec3(0, 2, 1));  // reversed
  EXPECT_LT(glm::length(m.normals[0] - glm::vec3(0, 0, 1)),
            1e-6f);  // inverse transpose, renormalised
  EXPECT_GT(glm::dot(testing::face_normal(m, 0), m.normals[0]), 0.9999f);
  EXPECT_LT(glm::length(glm::vec3(m.tangents[0]) - glm::vec3(-1, 0, 0)), 1e-6f);
  EXPECT_EQ(m.tangents[0].w, -1.0f);
  // The bitangent cross(N, T) w is the transformed bitangent (0, 1, 0).
  EXPECT_LT(glm::length(glm::cross(m.normals[0], glm::vec3(m.tangents[0])) * m.tangents[0].w -
                        glm::vec3(0, 1, 0)),
            1e-6f);
  // A shear: normals by the inverse transpose stay perpendicular to the transformed surface.
  TriangleMesh s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}};
  s.normals.assign(3, glm::vec3(0, 1, 0));
  s.triangles = {{0, 2, 1}};
  glm::dmat4 shear(1.0);
  shear[0][1] = 0.5;  // y += 0.5 x
  apply_transform(s, shear);
  EXPECT_NEAR(glm::dot(s.normals[0], s.positions[1] - s.positions[0]), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(s.normals[0]), 1.0f, 1e-6f);
}

TEST(Ground, SquareAtHeightFacingUp) {
  scene::Ground g;
  g.height = -0.25;
  g.half_size = 3;
  g.uv_scale = 2;
  const TriangleMesh m = make_ground_mesh(g, 7);
  EXPECT_TRUE(m.is_ground);
  EXPECT_EQ(m.material, 7u);
  ASSERT_EQ(m.positions.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 2u);
  float area = 0;
  for (size_t t = 0; t < 2; ++t) {
    const glm::uvec3 f = m.triangles[t];
    const glm::vec3 c =
        glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]);
    EXPECT_GT(c.y, 0);  // counter-clockwise seen from +Y
    area += 0.5f * glm::length(c);
  }
  EXPECT_FLOAT_EQ(area, 36.0f);  // side 2 half_size
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(m.positions[i].y, -0.25f);
    EXPECT_EQ(std::fabs(m.positions[i].x), 3.0f);
    EXPECT_EQ(std::fabs(m.positions[i].z), 3.0f);
    EXPECT_EQ(m.normals[i], glm::vec3(0, 1, 0));
    EXPECT_EQ(m.uvs[i], glm::vec2(m.positions[i].x, m.positions[i].z) / 2.0f);
    // The bitangent points to decreasing v (= decreasing z): up the image.
    EXPECT_EQ(glm::cross(m.normals[i], glm::vec3(m.tangents[i])) * m.tangents[i].w,
              glm::vec3(0, 0, -1));
  }
}

TEST_F(SceneImport, MaterialsTexturesAndErrors) {
  write("cube.obj", kCubeObj);
  write("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  image::Image tex(1, 1, 3);
  tex.data = {0.5f, 0.5f, 0.5f};
  image::write_png(dir_ / "albedo.png", tex);
  write("scene.json",
        R"({"meshes": [{"file": "tri.off", "material": "b"}, {"file": "tri.off", "material": "a"},
                                     {"file": "tri.off", "material": "b"}],
      "materials": {"a": {"type": "lambert"}, "b": {"type": "phong"}, "unused": {"type": "lambert"}},
      "ground": {"material": "a", "half_size": 5},
      "environment": {"constant": [1, 1, 1]}})");
  const LoadedScene ls = import_scene(scene::load_scene(dir_ / "scene.json"));
  // In order of first use; unused materials are not resolved.
  ASSERT_EQ(ls.materials.size(), 2u);
  EXPECT_EQ(ls.materials[0].desc.name, "b");
  EXPECT_EQ(ls.meshes[1].material, 1u);
  EXPECT_EQ(ls.meshes[2].material, 0u);
  EXPECT_EQ(ls.meshes[3].material, 1u);  // the ground, last
  EXPECT_TRUE(ls.meshes[3].is_ground);
  EXPECT_TRUE(ls.report.entries[0].normals_generated);

  write("tex.json", R"({"meshes": [{"file": "cube.obj", "material": "t"}],
      "materials": {"t": {"type": "lambert", "albedo_texture": "albedo.png"}},
      "environment": {"constant": [1, 1, 1]}})");
  EXPECT_EQ(error_of([&] { import_scene(scene::load_scene(dir_ / "tex.json")); }),
            (dir_ / "cube.obj").string() +
                ": material \"t\" has textures but the mesh has no texture coordinates");
  write("bad.json", R"({"meshes": [{"file": "tri.off", "material": "a"}],
      "materials": {"a": {"type": "lambert"}}, "environment": {"constant": [1, 1, 1]}})");
  write("tri.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n");
  EXPECT_EQ(error_of([&] { import_scene(scene::load_scene(dir_ / "bad.json")); }),
            (dir_ / "tri.off").string() + ": face 0: vertex index 5 out of range (3 vertices)");
}

}  // namespace
}  // namespace trillium::pipeline
