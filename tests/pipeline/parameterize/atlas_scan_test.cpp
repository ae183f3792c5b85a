// The atlas on the scanned meshes of libcgal-demo: the contract, and utilization >= 50%.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <filesystem>
#include <string>

#include "pipeline/import/scene_import.h"
#include "pipeline/parameterize/atlas.h"
#include "tests/pipeline/parameterize/atlas_checks.h"

namespace trillium::pipeline::parameterize {
namespace {

// A scan from libcgal-demo's data (extracted into the build tree by this folder's CMakeLists),
// read and cleaned by the importer as the bake reads it.
TriangleMesh cgal_scan(const std::string& name) {
  TriangleMesh m = read_mesh_file(std::filesystem::path(TRILLIUM_CGAL_MESHES) / name);
  ImportReport::Entry entry;
  clean_mesh(m, entry);
  return m;
}

double extent(const TriangleMesh& m) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  return glm::length(hi - lo);
}

void check_scan(const std::string& file, int resolution) {
  SCOPED_TRACE(file + " at " + std::to_string(resolution));
  const TriangleMesh m = cgal_scan(file);
  const Atlas a = build_atlas(m, {.resolution = resolution});
  // Measured (this implementation): bunny00 72%, ChineseDragon-10kv 70% at 512^2.
  EXPECT_GE(a.stats.utilization, 0.5) << a.stats.summary(file);
  EXPECT_LE(a.stats.density_ratio, 1.9 + 1e-6);
  EXPECT_EQ(testing::bilinear_violations(a), 0u);
  testing::expect_covered_matches_faces(a);
  testing::expect_samples_on_surface(a, extent(m));
  testing::expect_gutter_samples_clamp_to_chart(a);
  const double sampled = testing::density_ratio(a);
  EXPECT_LE(sampled, a.stats.density_ratio * (1.0 + 1e-6));
}

TEST(AtlasScans, BunnyHoldsTheContractAtHalfUtilization) {
  check_scan("bunny00.off", 512);
}

TEST(AtlasScans, DragonHoldsTheContractAtHalfUtilization) {
  check_scan("ChineseDragon-10kv.off", 512);
}

TEST(AtlasScans, DragonIsTheSameForAnyThreadCount) {
  tbb::global_control allow(tbb::global_control::max_allowed_parallelism, 8);
  const TriangleMesh m = cgal_scan("ChineseDragon-10kv.off");
  const Atlas one = build_atlas(m, {.resolution = 256, .threads = 1});
  const Atlas three = build_atlas(m, {.resolution = 256, .threads = 3});
  ASSERT_EQ(one.samples.size(), three.samples.size());
  EXPECT_EQ(one.atlas_uv, three.atlas_uv);
  EXPECT_EQ(one.texel_sample, three.texel_sample);
  EXPECT_EQ(one.face_chart, three.face_chart);
  for (size_t i = 0; i < one.samples.size(); ++i) {
    ASSERT_EQ(one.samples[i].face, three.samples[i].face) << i;
    ASSERT_EQ(one.samples[i].barycentric, three.samples[i].barycentric) << i;
    ASSERT_EQ(one.samples[i].position, three.samples[i].position) << i;
    ASSERT_EQ(one.samples[i].frame.t, three.samples[i].frame.t) << i;
  }
}

}  // namespace
}  // namespace trillium::pipeline::parameterize
