// The sample scene tiles-city against `trillium reference` (issue 16: a textured 10-lobe floor
// and a glossy ceramic bunny match the exact renderer within 3 dB of its own noise). One bake
// at the all-frequency preset, lit by the scene's own city.exr and by blender-data's sunset.exr
// (the map). Each is rendered by the CPU evaluator in the lookup mode at 256², SSAA 2,
// and scored against a 256-spp reference (seed 0) on two masks, 2 px in from their edges: the
// ground off the bunny (the reference's coverage less the bunny's, from --no-ground) and the
// bunny. The noise is the seed-1 reference against seed 0, with the same peak (the mask's 99.5th
// percentile of the seed-0 reference).
//
// Measured (CPU, 256 remainder samples, the preset's view grids: 32 views, and more for GGX lobes
// sharper than that, BakeSettings::views_for; docs/glossy.md):
//   city    ground 38.47 dB against 39.96 dB of noise, mean ratios 0.995 / 0.996 / 0.998;
//           bunny  40.97 dB against 42.52 dB, 0.997 / 0.994 / 0.995
//   sunset  ground 41.65 dB against 40.30 dB, 0.995 / 0.993 / 0.995;
//           bunny  38.97 dB against 39.75 dB, 0.991 / 0.991 / 0.992
// (the bunny 41.00 and 38.95 dB before its footprint counted the next samples' triangles,
// docs/glossy.md), with the floor's U read from the remainder mirrored below the horizon
// (docs/glossy.md, "The horizon's mirror"); before it the grounds measured 38.31 and 40.01 dB (the
// sunset's 0.985 / 0.988 / 0.992) and the bunny 40.98 and 38.71 dB. Targets: within 3 dB of the
// noise and every channel within 2 %; the thresholds sit a little under the measured figures. At 32
// views for every lobe the grounds measured 38.40 and 39.93 dB, the bunny 40.97 and 38.67 dB; at 16
// views the grounds measured 37.70 and 38.59 dB; at the former 64 remainder samples the sunset's
// ground measured 36.07 dB, 2.4 % dark, and fails the targets.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/samples/scenes/reference_renders.h"
#include "tests/samples/scenes/sample_assets.h"
#include "tests/support/files.h"
#include "tests/support/image_score.h"
#include "tests/support/tools.h"

namespace trillium::samples {
namespace {

namespace fs = std::filesystem;

const auto* const kAssetsEnvironment = ::testing::AddGlobalTestEnvironment(new AssetsScript);

using testing::run_ok;
using testing::tool;

// The installed tiles-city scene with every asset path absolute and the environment `env`.
fs::path scene_lit_by(const fs::path& dir, const std::string& env) {
  const fs::path scenes = kSampleAssets / "scenes";
  nlohmann::json j = nlohmann::json::parse(testing::slurp(scenes / "tiles-city.json"));
  const auto absolute = [&](nlohmann::json& v) {
    v = fs::weakly_canonical(scenes / v.get<std::string>()).string();
  };
  for (auto& m : j.at("meshes")) absolute(m.at("file"));
  for (auto& [name, m] : j.at("materials").items())
    for (const char* k : {"base_color_texture", "metallic_roughness_texture"})
      if (m.contains(k)) absolute(m[k]);
  j["environment"]["file"] = (kSampleAssets / "environments" / (env + ".exr")).string();
  const fs::path out = dir / fmt::format("tiles-{}.json", env);
  std::ofstream(out) << j.dump(2);
  return out;
}

struct Expected {
  const char* env;
  double ground_psnr, bunny_psnr;  // thresholds, a little under the measured figures
};

TEST(TilesCity, TexturedFloorAndGlossyBunnyMatchTheReferenceUnderCityAndSunset) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("trillium-tiles-city-{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path object = dir / "object.glb";
  ASSERT_NO_FATAL_FAILURE(run_ok(
      fmt::format("{} bake {} --preset all-frequency -o {} -q", tool("trillium"),
                  (kSampleAssets / "scenes" / "tiles-city.json").string(), object.string())));
  for (const Expected& e : {Expected{"city", 38.2, 40.7}, Expected{"sunset", 41.3, 38.6}}) {
    SCOPED_TRACE(e.env);
    const fs::path scene = scene_lit_by(dir, e.env);
    const std::string size = "--size 256x256";
    const References refs = render_references(scene, dir, std::string(e.env) + "-", size);
    ASSERT_FALSE(HasFatalFailure());
    const image::Image &ref0 = refs.seed0, &ref1 = refs.seed1, &bunny = refs.mesh;
    const fs::path light = dir / fmt::format("{}-light.glb", e.env);
    const fs::path out = dir / fmt::format("{}-lookup.exr", e.env);
    ASSERT_NO_FATAL_FAILURE(run_ok(
        fmt::format("{} light {} --strategy lookup -o {} -q", tool("trillium"),
                    (kSampleAssets / "environments" / (std::string(e.env) + ".exr")).string(),
                    light.string())));
    ASSERT_NO_FATAL_FAILURE(run_ok(fmt::format(
        "{} {} --light {} --scene {} --headless --cpu --ssaa 2 {} --mode wavelet-lookup --out {} "
        "--no-stream -q",
        tool("trillium-player"), object.string(), light.string(), scene.string(), size,
        out.string())));
    const image::Image img = image::read_image(out, false);
    ASSERT_EQ(ref0.channels, 4);
    ASSERT_EQ(bunny.channels, 4);
    ASSERT_EQ(img.width, ref0.width);
    ASSERT_EQ(img.height, ref0.height);
    const Mask ground = ground_mask(ref0, bunny);
    const Mask mesh = mesh_mask(ref0, bunny);
    for (const auto& [part, m, threshold] :
         {std::tuple{"ground", &ground, e.ground_psnr}, std::tuple{"bunny", &mesh, e.bunny_psnr}}) {
      const auto in = [m](int x, int y) { return m->at(x, y); };
      const double peak = testing::peak_over(ref0, in);
      const testing::ImageScore noise = testing::score_image(ref0, ref1, peak, in),
                                s = testing::score_image(ref0, img, peak, in);
      std::printf(
          "[tiles-city] %s %s: %.2f dB against %.2f dB of noise, mean ratio %.4f %.4f %.4f\n",
          e.env, part, s.psnr, noise.psnr, s.channel_ratio[0], s.channel_ratio[1],
          s.channel_ratio[2]);
      EXPECT_GE(s.psnr, noise.psnr - 3.0) << part;
      EXPECT_GE(s.psnr, threshold) << part;
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(s.channel_ratio[c], 1.0, 0.02) << part << " channel " << c;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trillium::samples
