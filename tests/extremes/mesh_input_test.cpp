// Extreme and broken mesh inputs (issue 7): an empty mesh and a mesh of only degenerate faces
// are refused with the file and the problem named, a non-zero exit and no archive left behind;
// zero-area faces, duplicate vertices, non-manifold edges, flipped or missing normals and missing
// texcoords are valid input and must give a finite image within tolerance of the reference.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "tests/extremes/harness.h"

namespace trillium::extremes {
namespace {

void expect_refused(const std::string& name, const std::string& obj, const std::string& problem) {
  TempDir dir("mesh-" + name);
  write_text(dir / (name + ".obj"), obj);
  SceneSpec s;
  s.meshes = {name + ".obj|white|1"};
  write_scene(dir / "scene.json", s);
  const fs::path out = dir / "object.glb";
  const Result r = run(fmt::format("{} bake {} -o {} -q --level 2 --atlas-res 16 --threads 2",
                                   tool("trillium"), (dir / "scene.json").string(), out.string()));
  EXPECT_NE(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find((dir / (name + ".obj")).string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(problem), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(ExtremeMeshes, EmptyMeshIsRefusedNamingTheFile) {
  expect_refused("empty", "# no vertices, no faces\n", "the mesh has no faces");
}

TEST(ExtremeMeshes, OnlyDegenerateFacesIsRefusedNamingTheFile) {
  expect_refused("collinear", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
                 "no face is left after dropping 1 zero-area");
}

// A unit-albedo quad under the white furnace: the answer is 1 wherever the shading normal
// points up. Tolerance: 2e-3 on the mean ratio (measured 7.3e-4 on every valid quad: the level-3
// Lambert slice's projection error; the reference is exact here: cosine sampling of a constant).
void expect_furnace(const std::string& name, const std::string& obj, double expected = 1.0) {
  TempDir dir("mesh-" + name);
  write_text(dir / (name + ".obj"), obj);
  SceneSpec s;
  s.meshes = {name + ".obj|white|1"};
  write_scene(dir / "scene.json", s);
  const Outcome o =
      bake_light_compare(dir, dir / "scene.json", "--level 3 --atlas-res 16", "--level 3", 16);
  ASSERT_TRUE(all_finite(o.runtime));
  EXPECT_GT(o.report.pixels, 100u);
  EXPECT_NEAR(o.report.mean_reference_rgb, expected, 1e-3) << describe(o.report);
  EXPECT_NEAR(o.report.mean_ratio, 1.0, 2e-3) << describe(o.report);
  std::cout << name << ": " << describe(o.report) << "\n";
}

const char* kQuadVerts = "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\n";

TEST(ExtremeMeshes, CleanQuadBaseline) {
  expect_furnace("clean", quad_obj(1.0));
}

TEST(ExtremeMeshes, ZeroAreaFacesAreDropped) {
  // A sliver (vertex 5 on the diagonal) and a repeated-index face beside two good triangles.
  expect_furnace("zero-area",
                 std::string(kQuadVerts) + "v 0 0 0\nf 1 4 3\nf 1 3 2\nf 1 5 3\nf 2 2 3\n");
}

TEST(ExtremeMeshes, DuplicateVerticesAreHarmless) {
  // The second triangle uses copies of vertices 1 and 3.
  expect_furnace("duplicates", std::string(kQuadVerts) + "v -1 0 -1\nv 1 0 1\nf 1 4 3\nf 5 6 2\n");
}

TEST(ExtremeMeshes, NonManifoldEdgeIsBaked) {
  // Four triangles on the diagonal 1-3: the quad's two and two fins standing on it. The fins
  // occlude, so the answer is the reference's, not 1.
  TempDir dir("mesh-nonmanifold");
  write_text(
      dir / "fins.obj",
      std::string(kQuadVerts) + "v 0 0.5 0\nv 0.2 0.5 -0.2\nf 1 4 3\nf 1 3 2\nf 1 3 5\nf 3 1 6\n");
  SceneSpec s;
  s.meshes = {"fins.obj|white|1"};
  write_scene(dir / "scene.json", s);
  const Outcome o =
      bake_light_compare(dir, dir / "scene.json", "--level 4 --atlas-res 32", "--level 4", 64);
  ASSERT_TRUE(all_finite(o.runtime));
  std::cout << "non-manifold: " << describe(o.report) << "\n";
  // Measured: relmse 2.1e-2, mean ratio 1.027 (thin single-sided fins through a 32^2 atlas at
  // level 4: the fins' own texels are few and their contact shadow is smoothed; the reference's
  // noise at 64 spp is below 1e-3). Tolerance: relmse 0.05, mean 5 % (the measurement x ~2).
  EXPECT_LT(o.report.relmse, 0.05) << describe(o.report);
  EXPECT_NEAR(o.report.mean_ratio, 1.0, 0.05) << describe(o.report);
}

TEST(ExtremeMeshes, FlippedNormalsAreBlackInBothRenderers) {
  // Normals point down while the winding (and the camera) say up. Both renderers shade with the
  // given normal and see the camera behind it, so both give (nearly) black: measured covered
  // means 0.0115 (reference) and 7e-4 (runtime) where a consistent normal gives 1. Finite and
  // dark is asserted, not agreement: which side such a surface shows is an importer policy
  // (flip normals to the winding, or warn) that issue 7 leaves open (see its report).
  TempDir dir("mesh-flipped");
  write_text(dir / "flipped.obj",
             std::string(kQuadVerts) + "vn 0 -1 0\nf 1//1 4//1 3//1\nf 1//1 3//1 2//1\n");
  SceneSpec s;
  s.meshes = {"flipped.obj|white|1"};
  write_scene(dir / "scene.json", s);
  const Outcome o =
      bake_light_compare(dir, dir / "scene.json", "--level 3 --atlas-res 16", "--level 3", 16);
  ASSERT_TRUE(all_finite(o.runtime));
  std::cout << "flipped: runtime " << covered_mean(o.runtime) << ", reference "
            << covered_mean(o.reference) << "\n";
  EXPECT_LT(covered_mean(o.runtime), 0.05);
  EXPECT_LT(covered_mean(o.reference), 0.05);
}

TEST(ExtremeMeshes, MissingNormalsAreComputed) {
  expect_furnace("no-normals", quad_obj(1.0, true, false));
}

TEST(ExtremeMeshes, MissingTexcoordsAreParameterized) {
  expect_furnace("no-texcoords", quad_obj(1.0, false, true));
}

}  // namespace
}  // namespace trillium::extremes
