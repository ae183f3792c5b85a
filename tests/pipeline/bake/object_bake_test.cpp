// The bake end to end on small scenes: determinism, sharding, material lobes, visibility sanity.
#include "pipeline/bake/object_bake.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "format/basis/geodesic_tree.h"
#include "format/container/archive_io.h"
#include "format/scene/scene.h"

namespace trillium::pipeline {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("trillium_bake_test_" + name + "_" + std::to_string(getpid()));
  fs::create_directories(d);
  return d;
}

// A unit box standing on the ground, one material per part: a small, fast scene.
fs::path write_box_scene(const fs::path& dir, const std::string& box_material_json) {
  std::ofstream obj(dir / "box.obj");
  obj << "v -0.5 0 -0.5\nv 0.5 0 -0.5\nv 0.5 0 0.5\nv -0.5 0 0.5\n"
         "v -0.5 1 -0.5\nv 0.5 1 -0.5\nv 0.5 1 0.5\nv -0.5 1 0.5\n"
         "f 1 2 3 4\nf 8 7 6 5\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n";
  obj.close();
  std::ofstream js(dir / "scene.json");
  js << R"({"meshes": [{"file": "box.obj", "material": "box"}],
            "materials": {"box": )"
     << box_material_json << R"(,
                          "floor": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
            "ground": {"height": 0.0, "half_size": 20.0, "material": "floor"},
            "camera": {"position": [2, 2, 3], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_y_deg": 40},
            "image": {"width": 64, "height": 64},
            "environment": {"constant": [1, 1, 1]}})";
  return dir / "scene.json";
}

BakeSettings small_settings() {
  BakeSettings s;
  s.level = 3;
  s.rays_per_side = 1;
  s.visibility = {Budget::Kind::kKeep, 24, 0, 1};
  s.atlas.resolution = 32;
  s.atlas.ground_resolution = 32;
  s.view_resolution = 3;
  s.slice_quadrature = {2, 64};
  return s;
}

std::vector<uint8_t> bytes_of(const format::ObjectArchive& a) {
  return format::object_archive_bytes(a);
}

TEST(ObjectBake, SameBytesForAnyThreadCount) {
  const fs::path dir = temp_dir("threads");
  const scene::Scene sc =
      scene::load_scene(write_box_scene(dir, R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})"));
  BakeSettings s = small_settings();
  s.threads = 1;
  const auto one = bytes_of(bake_object(sc, s));
  s.threads = 2;
  const auto two = bytes_of(bake_object(sc, s));
  EXPECT_EQ(one, two);
  fs::remove_all(dir);
}

// The same scene in two checkouts (one of them nested deeper) gives the same bytes: the archive
// names its meshes relative to the scene file, and holds no absolute path of the machine.
TEST(ObjectBake, SameBytesFromAnyDirectory) {
  const fs::path a = temp_dir("checkout_a"), b = temp_dir("checkout_b") / "deeper" / "still";
  fs::create_directories(b);
  const std::string lambert = R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})";
  const BakeSettings s = small_settings();
  const auto in_a = bytes_of(bake_object(scene::load_scene(write_box_scene(a, lambert)), s));
  const auto in_b = bytes_of(bake_object(scene::load_scene(write_box_scene(b, lambert)), s));
  EXPECT_EQ(in_a, in_b);
  const std::string text(in_a.begin(), in_a.end());
  EXPECT_EQ(text.find(a.string()), std::string::npos) << "the checkout's path is in the archive";
  EXPECT_EQ(text.find(fs::temp_directory_path().string()), std::string::npos);
  EXPECT_NE(text.find("\"box.obj\""), std::string::npos) << "the mesh is named by its file";
  fs::remove_all(a);
  fs::remove_all(b.parent_path().parent_path());
}

TEST(ObjectBake, ShardsMergeIntoTheSingleBakesBytes) {
  const fs::path dir = temp_dir("shards");
  const scene::Scene sc =
      scene::load_scene(write_box_scene(dir, R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})"));
  for (Budget b : {Budget{Budget::Kind::kKeep, 24, 0, 1}, Budget{Budget::Kind::kDense, 0, 0, 1}}) {
    BakeSettings s = small_settings();
    s.visibility = b;
    const auto single = bytes_of(bake_object(sc, s));
    std::vector<format::ObjectArchive> shards;
    std::vector<std::string> names;
    for (int i : {2, 0, 1}) {  // any order
      s.shard_index = i;
      s.shard_count = 3;
      // Through the file format, as `trillium merge` sees them.
      shards.push_back(
          format::ArchiveReader::from_bytes(bytes_of(bake_object(sc, s))).read_object());
      names.push_back("shard" + std::to_string(i));
    }
    EXPECT_EQ(bytes_of(merge_shards(shards, names)), single) << "budget " << b.describe();
    // A missing shard is refused with a clear message.
    shards.pop_back();
    names.pop_back();
    EXPECT_THROW(merge_shards(shards, names), std::invalid_argument);
  }
  fs::remove_all(dir);
}

TEST(ObjectBake, MaterialsBecomeTheirLobes) {
  const fs::path dir = temp_dir("lobes");
  const scene::Scene sc = scene::load_scene(write_box_scene(
      dir,
      R"({"type": "metallic-roughness", "base_color": [0.9, 0.6, 0.2], "metallic": 1.0, "roughness": 0.3})"));
  const format::ObjectArchive a = bake_object(sc, small_settings());
  // Two materials: the uniform metallic-roughness box (2 lobes) and the Lambert floor (1 lobe).
  ASSERT_EQ(a.materials.size(), 2u);
  EXPECT_TRUE(a.weights.empty());  // uniform materials carry no weight texture
  EXPECT_EQ(a.lobes.size(), 3u);
  for (const auto& m : a.materials) EXPECT_EQ(m.weight_texture, -1);
  for (const auto& l : a.lobes) {
    if (l.kind == "lambert") {
      EXPECT_EQ(l.views.slice_count(), 1u);
    } else {
      EXPECT_EQ(l.views.slice_count(), 9u);
    }
  }
  fs::remove_all(dir);
}

// A lobe sharper than the view grid gets a finer one (BakeSettings::views_for): n = 1 +
// ceil(2 pi / (1.287 alpha)), alpha = roughness^2, clamped to [view_resolution,
// sharp_view_resolution], for the GGX kinds only; the thinned quadrature keeps the slices' cost.
TEST(ObjectBake, SharpLobesGetAFinerViewGrid) {
  BakeSettings s;
  s.view_resolution = 32;
  s.sharp_view_resolution = 64;
  EXPECT_EQ(s.views_for(LobeModel::lambert()), 1u);
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(false, 1.0, 0.3)), 56u);  // 1 + ceil(54.25)
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(true, 1.0, 0.3)), 56u);
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(false, 1.0, 0.1)), 64u);  // clamped
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(false, 1.0, 0.6)), 32u);  // 15, raised to the base
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(true, 0.0, 0.3)), 32u);   // the diffuse term alone
  EXPECT_EQ(s.views_for(LobeModel::mr_term(brdf::MrLobe::kDiffuse, 0.3)), 32u);
  EXPECT_EQ(s.views_for(LobeModel::phong_specular(100.0)), 32u);  // not a GGX lobe
  EXPECT_EQ(s.quadrature_for(32).samples_per_side, s.slice_quadrature.samples_per_side);
  EXPECT_EQ(s.quadrature_for(64).samples_per_side, s.slice_quadrature.samples_per_side / 2);
  s.sharp_view_resolution = 0;  // --views n: every lobe at n
  EXPECT_EQ(s.views_for(LobeModel::mr_uniform(false, 1.0, 0.1)), 32u);

  // In an archive: a roughness-0.3 metal box (2 lobes) on a Lambert floor, base grid 4, up to 8.
  const fs::path dir = temp_dir("sharp_views");
  const scene::Scene sc = scene::load_scene(write_box_scene(
      dir,
      R"({"type": "metallic-roughness", "base_color": [0.9, 0.6, 0.2], "metallic": 1.0, "roughness": 0.3})"));
  BakeSettings b = small_settings();
  b.view_resolution = 4;
  b.sharp_view_resolution = 8;
  BakeReport rep;
  const format::ObjectArchive a = bake_object(sc, b, &rep);
  ASSERT_EQ(a.lobes.size(), 3u);
  for (const auto& l : a.lobes) EXPECT_EQ(l.views.slice_count(), l.kind == "lambert" ? 1u : 64u);
  ASSERT_EQ(rep.details["lobes"].size(), 3u);  // what bake --json reports of each lobe
  for (const auto& l : rep.details["lobes"])
    EXPECT_EQ(l["views_per_side"], l["kind"] == "lambert" ? 1 : 8) << l.dump();
  fs::remove_all(dir);
}

TEST(ObjectBake, FarGroundTexelsSeeTheirWholeHemisphere) {
  const fs::path dir = temp_dir("ground");
  const scene::Scene sc =
      scene::load_scene(write_box_scene(dir, R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})"));
  BakeSettings s = small_settings();
  s.visibility = {Budget::Kind::kDense, 0, 0, 3};
  const format::ObjectArchive a = bake_object(sc, s);
  ASSERT_EQ(a.visibility.size(), 2u);  // box, then the ground
  const auto& ground = a.visibility[1].coefficients;
  const auto& tree = basis::GeodesicTree::at_level(3);
  // The ground's first covered texel is at a corner of its textured square, 2 box sizes away: the
  // box subtends little; V integrates to nearly the hemisphere's 2 pi above the horizon, plus the
  // 2 pi below it where the bake stores 1 (the cosine-weighted BRDF is 0 there).
  const auto f = ground.decode(0);
  double integral = 0;
  for (int r = 0; r < 20; ++r)
    integral += f.roots[r] * std::sqrt(tree.area(tree.shape().root_id(r)));
  EXPECT_GT(integral, 2 * std::numbers::pi + 0.93 * 2 * std::numbers::pi);
  EXPECT_LT(integral, 4 * std::numbers::pi + 1e-3);
  fs::remove_all(dir);
}

TEST(ObjectBake, InterruptedBakeLeavesNoArchive) {
  const fs::path dir = temp_dir("interrupt");
  const fs::path scene = write_box_scene(dir, R"({"type": "lambert", "albedo": [0.8, 0.8, 0.8]})");
  const fs::path out = dir / "out.glb";
  const std::string exe = std::string(TRILLIUM_BINARY_DIR) + "/bin/trillium";
  const pid_t pid = fork();
  if (pid == 0) {
    // A bake long enough to be interrupted mid-way (level 6, 256^2 texels).
    execl(exe.c_str(), exe.c_str(), "bake", scene.c_str(), "-o", out.c_str(), "--level", "6",
          "--atlas-res", "256", "-q", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status)) << "the bake did not exit cleanly";
  EXPECT_NE(WEXITSTATUS(status), 0);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(
        e.path().extension() == ".glb" || e.path().string().find("out.glb") != std::string::npos,
        false)
        << "left behind: " << e.path();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trillium::pipeline
