// The all-frequency preset against the independent renderer (issue 12): each open golden scene
// (tests/data/golden, Blender Cycles at 1024 spp) baked with `--preset all-frequency`, lit by
// `trillium light` and rendered by `trillium-player --cpu` in the lookup mode at SSAA 2, scored as
// ../shared/tools/score_golden.py scores it: PSNR = 20 log10(P / RMSE) over the interior mask
// (masks.exr G), P the README's peak, and the mean ratio over the same pixels.
//
// Thresholds are a little under the values measured (printed):
//   sphere-sun    lookup 38.83 dB, mean ratio 0.9985; the level-4 rotation table 38.81 dB,
//                 0.9989
//   bunny-forest  lookup 47.66 dB, mean ratio 0.9989 (47.61 dB, 0.9990 when a tap blended two
//                 mip levels); the level-4 table 47.52 dB, 0.9984
// and the two modes at the same level within 0.5 dB of each other. Both are Lambert scenes,
// which both wavelet modes shade in occlusion form (the unoccluded irradiance, exact, minus what
// O = 1 - V takes away; docs/all-frequency-lighting.md). Before it, lookup scored 38.25 dB,
// 0.9934 and 45.81 dB, 0.9949; with one tap per child at every depth, bunny-forest was 40.67 dB,
// 0.985. Before the table had it, the table scored 37.85 dB and 46.16 dB, 0.9968.
//
// Convergence (64 kept nodes, lookup): the error against Cycles falls with the level.
//   sphere-sun    27.6 / 31.5 / 38.8 dB at levels 2 / 3 / 4: each level gains 3 dB
//   bunny-forest  39.8 / 46.0 / 47.7 dB at levels 1 / 2 / 3 (47.7 at 4): each level closes at
//                 least half of what separates it from an exact render's score against Cycles
//                 (its noise-limited ceiling, the 45.9 dB seed floor + 3 dB = 48.9 dB), and
//                 level 3 is within 1.7 dB of it
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/support/image_score.h"
#include "tests/support/tools.h"

namespace trillium {
namespace {

namespace fs = std::filesystem;

using Score = testing::ImageScore;

// Against `ref` over the interior mask of `masks`, or with `mesh_only` over its mesh pixels
// (masks.exr B = 1).
Score score_against(const image::Image& ref, const image::Image& masks, const image::Image& img,
                    double peak, bool mesh_only) {
  return testing::score_image(ref, img, peak, [&](int x, int y) {
    return masks.at(x, y, 1) >= 0.5f && !(mesh_only && std::fabs(masks.at(x, y, 2) - 1.0f) > 0.5f);
  });
}

// Against the golden's Cycles render.
Score score(const fs::path& golden, const image::Image& img, double peak, bool mesh_only = false) {
  return score_against(image::read_image(golden / "cycles.exr", false),
                       image::read_image(golden / "masks.exr", false), img, peak, mesh_only);
}

// The 99.5th percentile of an image's R, G, B values over the interior mask (the goldens' peak).
double peak_of(const image::Image& img, const image::Image& masks) {
  return testing::peak_over(img, [&](int x, int y) { return masks.at(x, y, 1) >= 0.5f; });
}

struct Golden {
  const char* name;
  double peak;      // tests/data/golden/README.md
  double min_psnr;  // lookup
  double max_ratio_error;
  bool with_table;  // also render the level-4 rotation table and compare
};

void PrintTo(const Golden& g, std::ostream* os) {
  *os << g.name;
}

class GoldenPrt : public ::testing::TestWithParam<Golden> {};

using testing::run_ok;
using testing::tool;

// A fresh folder for one test's files, trillium-golden-<name>-<pid>: per process, so that two
// suites on one machine do not share (and delete) each other's files.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("trillium-golden-{}-{}", name, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// What a user runs at the all-frequency preset: `scene` baked, `env` lit with --strategy lookup,
// the lookup mode rendered on the CPU at `ssaa`, into dir/lookup.exr (returned). A failed step
// fails the test: check HasFatalFailure().
fs::path render_lookup(const fs::path& scene, const fs::path& env, const fs::path& dir,
                       int ssaa = 2) {
  const fs::path object = dir / "object.glb", light = dir / "light.glb", out = dir / "lookup.exr";
  for (const std::string& c :
       {fmt::format("{} bake {} --preset all-frequency -o {} -q", tool("trillium"), scene.string(),
                    object.string()),
        fmt::format("{} light {} -o {} -q --strategy lookup", tool("trillium"), env.string(),
                    light.string()),
        fmt::format("{} {} --light {} --scene {} --headless --cpu --ssaa {} --mode wavelet-lookup "
                    "--out {} --no-stream -q",
                    tool("trillium-player"), object.string(), light.string(), scene.string(), ssaa,
                    out.string())}) {
    run_ok(c);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return out;
}

TEST_P(GoldenPrt, AllFrequencyPresetMatchesTheIndependentRenderer) {
  const Golden& g = GetParam();
  const fs::path golden = fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / g.name;
  const fs::path dir = fresh_dir(fmt::format("prt-{}", g.name));
  const fs::path scene = golden / "scene.json";
  const std::string env = g.name == std::string("sphere-sun") ? "sun_sky.exr" : "forest.exr";
  ASSERT_NO_FATAL_FAILURE(
      run_ok(fmt::format("{} bake {} --preset all-frequency -o {} -q", tool("trillium"),
                         scene.string(), (dir / "object.glb").string())));
  ASSERT_NO_FATAL_FAILURE(run_ok(fmt::format(
      "{} light {} -o {} -q --strategy {} --table-level 4", tool("trillium"),
      (golden / env).string(), (dir / "light.glb").string(), g.with_table ? "both" : "lookup")));
  auto render = [&](const char* mode) {
    const fs::path out = dir / fmt::format("{}.exr", mode);
    run_ok(
        fmt::format("{} {} --light {} --scene {} --headless --cpu --ssaa 2 --mode {} --out {} "
                    "--no-stream -q",
                    tool("trillium-player"), (dir / "object.glb").string(),
                    (dir / "light.glb").string(), scene.string(), mode, out.string()));
    return score(golden, image::read_image(out, false), g.peak);
  };
  const Score lookup = render("wavelet-lookup");
  std::printf("[golden] %s all-frequency, wavelet-lookup: %.2f dB, mean ratio %.4f\n", g.name,
              lookup.psnr, lookup.ratio);
  EXPECT_GE(lookup.psnr, g.min_psnr);
  EXPECT_NEAR(lookup.ratio, 1.0, g.max_ratio_error);
  if (g.with_table) {
    const Score table = render("wavelet-table");
    std::printf("[golden] %s all-frequency, wavelet-table (level 4): %.2f dB, mean ratio %.4f\n",
                g.name, table.psnr, table.ratio);
    EXPECT_NEAR(lookup.psnr, table.psnr, 0.5) << "lookup and table at the same level";
    EXPECT_NEAR(table.ratio, 1.0, g.max_ratio_error);
  }
  fs::remove_all(dir);
}

// The lookup mode at 64 kept nodes and levels `levels` on golden scene `name` (lit by `env`):
// the PSNR against Cycles at each level, printed.
std::vector<double> convergence(const char* name, const char* env, double peak,
                                const std::vector<int>& levels) {
  const fs::path golden = fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / name;
  const fs::path dir = fresh_dir(fmt::format("prt-convergence-{}", name));
  const fs::path scene = golden / "scene.json", light = dir / "light.glb";
  std::vector<double> psnr;
  run_ok(fmt::format("{} light {} -o {} -q --strategy lookup", tool("trillium"),
                     (golden / env).string(), light.string()));
  for (int level : levels) {
    if (::testing::Test::HasFatalFailure()) break;
    const fs::path obj = dir / fmt::format("level{}.glb", level), out = dir / "lookup.exr";
    run_ok(fmt::format("{} bake {} --preset all-frequency --level {} --coeffs 64 -o {} -q",
                       tool("trillium"), scene.string(), level, obj.string()));
    run_ok(fmt::format(
        "{} {} --light {} --scene {} --headless --cpu --ssaa 2 --mode wavelet-lookup --out {} "
        "--no-stream -q",
        tool("trillium-player"), obj.string(), light.string(), scene.string(), out.string()));
    if (::testing::Test::HasFatalFailure()) break;  // the bake or the render failed
    const Score s = score(golden, image::read_image(out, false), peak);
    std::printf("[convergence] %s level %d, 64 nodes: %.2f dB, mean ratio %.4f\n", name, level,
                s.psnr, s.ratio);
    psnr.push_back(s.psnr);
  }
  fs::remove_all(dir);
  return psnr;
}

TEST(GoldenPrtConvergence, LookupGainsWithEveryLevelOnTheSunScene) {
  const std::vector<double> psnr = convergence("sphere-sun", "sun_sky.exr", 0.8295, {2, 3, 4});
  ASSERT_EQ(psnr.size(), 3u);
  for (size_t i = 1; i < psnr.size(); ++i) {
    EXPECT_GE(psnr[i], psnr[i - 1] + 3.0) << "level " << i + 2;
  }
}

// Under the forest map the error falls until the golden's own noise limits what can be seen:
// an exact render scores the 45.9 dB seed floor + 3 dB against Cycles, so each level must close
// at least half of the gap that is left to that ceiling.
TEST(GoldenPrtConvergence, LookupGainsWithEveryLevelOnTheMapScene) {
  const double ceiling = 45.9 + 3.0;
  const std::vector<double> psnr = convergence("bunny-forest", "forest.exr", 1.0665, {1, 2, 3});
  ASSERT_EQ(psnr.size(), 3u);
  for (size_t i = 1; i < psnr.size(); ++i) {
    EXPECT_GE(psnr[i], psnr[i - 1] + 0.5 * (ceiling - psnr[i - 1])) << "level " << i + 1;
  }
  EXPECT_GE(psnr[2], 47.2) << "level 3";
}

// The rough metal bunny (issue 16): glossy lobes in occlusion form, the exact lobe against the
// unoccluded light and the preset's 32 x 32 view slices where V occludes. The mesh pixels
// against the golden's mesh noise floor of 34.9 dB (two Cycles seeds): the lookup mode measured
// 32.78 dB, mean ratios 0.986 / 0.985 / 0.986 (R, G, B), with each source's lobe widened by its
// spread (32.15 dB before); the slices alone (--sliced-lobes)
// 25.9 dB at 16 views and 15.7 dB at 8, where the blend of four slices 25 degrees apart turns a
// roughness-0.3 lobe into four. Targets: within 3 dB of the floor, every channel within 2 %.
TEST(GoldenGlossy, MetalBunnyIsWithinThreeDecibelsOfTheNoiseFloor) {
  const fs::path golden =
      fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / "bunny-metal-forest";
  const fs::path dir = fresh_dir("glossy");
  const fs::path out =
      render_lookup(golden / "scene.json", golden / "../bunny-forest/forest.exr", dir);
  ASSERT_FALSE(HasFatalFailure());
  const double mesh_floor = 34.9, peak = 2.998;
  const Score s = score(golden, image::read_image(out, false), peak, true);
  std::printf(
      "[golden] bunny-metal-forest mesh, wavelet-lookup: %.2f dB, mean ratio %.4f %.4f %.4f\n",
      s.psnr, s.channel_ratio[0], s.channel_ratio[1], s.channel_ratio[2]);
  // The target is the noise floor less 3 dB; the threshold sits a little under the measured
  // 34.83 dB, mean ratios 0.993 / 0.993 / 0.994 (34.88 dB before the footprint counted the
  // neighbours' triangles, docs/glossy.md), with the remainder's 256 samples and the
  // preset's view grids, 56 views for these lobes (34.83 dB when a tap of the light blended two
  // mip levels; 34.79 dB at 32 views, 34.41 dB at 16; 34.17 dB
  // and 0.986 at 64 samples; 32.78 dB before the footprint widening of docs/glossy.md).
  EXPECT_GE(s.psnr, mesh_floor - 3.0);
  EXPECT_GE(s.psnr, 34.5);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(s.channel_ratio[c], 1.0, 0.02) << "channel " << c;
  fs::remove_all(dir);
}

// The golden's scene with only the roughness changed, rendered in lookup mode at `ssaa` and
// scored on the mesh against `trillium reference` at 512 spp (seed 0); the reference's own noise
// is seed 1 scored against seed 0.
struct VariantScores {
  Score noise, render;
};
VariantScores score_metal_variant(double roughness, int ssaa) {
  const fs::path golden = fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden";
  const fs::path dir = fresh_dir(fmt::format("glossy-r{}", roughness));
  std::ifstream in(golden / "bunny-metal-forest" / "scene.json");
  nlohmann::json scene_json = nlohmann::json::parse(in);
  scene_json["meshes"][0]["file"] = (golden / "bunny-forest" / "mesh.ply").string();
  scene_json["environment"]["file"] = (golden / "bunny-forest" / "forest.exr").string();
  scene_json["materials"]["m"]["roughness"] = roughness;
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << scene_json.dump(1);
  VariantScores v;
  const fs::path out = render_lookup(scene, golden / "bunny-forest" / "forest.exr", dir, ssaa);
  if (::testing::Test::HasFatalFailure()) return v;
  for (int seed : {0, 1}) {
    run_ok(fmt::format("{} reference {} -o {} --spp 512 --seed {} -q", tool("trillium"),
                       scene.string(), (dir / fmt::format("ref{}.exr", seed)).string(), seed));
    if (::testing::Test::HasFatalFailure()) return v;
  }
  const image::Image masks = image::read_image(golden / "bunny-forest" / "masks.exr", false);
  const image::Image ref0 = image::read_image(dir / "ref0.exr", false);
  const double peak = peak_of(ref0, masks);
  v.noise = score_against(ref0, masks, image::read_image(dir / "ref1.exr", false), peak, true);
  v.render = score_against(ref0, masks, image::read_image(out, false), peak, true);
  std::printf(
      "[golden] roughness %.1f mesh, SSAA %d: reference noise %.2f dB; wavelet-lookup %.2f dB, "
      "mean ratio %.4f %.4f %.4f\n",
      roughness, ssaa, v.noise.psnr, v.render.psnr, v.render.channel_ratio[0],
      v.render.channel_ratio[1], v.render.channel_ratio[2]);
  fs::remove_all(dir);
  return v;
}

// Roughness 0.6: measured 41.43 dB against the reference's 40.69 dB of noise, mean ratios
// 0.993 / 0.993 / 0.994 (41.31 dB when a tap of the light blended two mip levels), with the
// remainder's 256 samples and 32 views (41.24 dB at 16 views;
// 39.25 dB, 0.988 at 64 samples). Target: within
// 3 dB of the reference's noise, every channel within 2 %.
TEST(GoldenGlossy, RoughMetalVariantMatchesTheReference) {
  const VariantScores v = score_metal_variant(0.6, 2);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_GE(v.render.psnr, v.noise.psnr - 3.0);
  EXPECT_GE(v.render.psnr, v.noise.psnr) << "a little under the measured 0.74 dB above the noise";
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v.render.channel_ratio[c], 1.0, 0.02) << "channel " << c;
}

// Roughness 0.1, the same target: a lobe about 1 degree wide, narrower than the normal's turn
// across a sample, so its highlights need the footprint widening, creases between triangles
// included (docs/glossy.md, "The larger of two estimates"). Measured at SSAA 2 20.38 dB against
// 23.14 dB of noise, mean ratios 1.009 / 1.007 / 1.007, at the preset's 64 views for these
// lobes; with the sample's own triangle alone it was about 0.23 dB short of the target at SSAA 2
// and passed only at SSAA 4 (20.57 dB).
TEST(GoldenGlossy, SharpMetalVariantMatchesTheReference) {
  const VariantScores v = score_metal_variant(0.1, 2);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_GE(v.render.psnr, v.noise.psnr - 3.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v.render.channel_ratio[c], 1.0, 0.02) << "channel " << c;
}

// A normal-mapped metal floor under the sunset map (issue 16), against Cycles
// (tests/data/golden/bunny-bumped-metal-sunset: bumps tilting the normal by up to 9 degrees, the
// floor scored where its view is at least 20 degrees above it; README there). The reference's
// own agreement with it, normal map included, is tests/pipeline/reference/golden_test.cpp's.
// The all-frequency preset in the lookup mode, CPU, SSAA 2, measured: ground 43.96 dB (noise
// 54.49 dB), behind the bunny (rows 120-179) 51.31 dB (noise 56.81 dB), in front of it (rows
// 180-255) 42.47 dB (noise 53.67 dB), the bunny 51.73 dB (noise 56.08 dB); ground mean ratios
// 0.997 / 0.998 / 0.998, the bunny's 0.989 / 0.993 / 0.995. Behind the bunny U reads the
// remainder mirrored below the horizon (docs/glossy.md, "The horizon's mirror"); with the plain
// remainder it was 48.17 dB, ratios 0.993 / 0.995 / 0.995, and the ground 43.45 dB, which these
// thresholds refuse. The target, 3 dB from the noise, is not met on this golden (issue 16
// stays open; docs/glossy.md says where the error is): the thresholds sit a little under the
// figures.
TEST(GoldenGlossy, NormalMappedFloorMatchesTheIndependentRenderer) {
  const fs::path golden =
      fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / "bunny-bumped-metal-sunset";
  const fs::path dir = fresh_dir("bumped");
  const fs::path out = render_lookup(golden / "scene.json", golden / "sunset.exr", dir);
  ASSERT_FALSE(HasFatalFailure());
  const image::Image cycles = image::read_image(golden / "cycles.exr", false),
                     masks = image::read_image(golden / "masks.exr", false);
  const double peak = 1.354;  // README
  const auto region = [&](float id, int first_row, int end_row) {
    return [&masks, id, first_row, end_row](int x, int y) {
      return masks.at(x, y, 1) >= 0.5f && y >= first_row && y < end_row &&
             std::fabs(masks.at(x, y, 2) - id) < 0.5f;
    };
  };
  const image::Image img = image::read_image(out, false);
  struct Part {
    const char* name;
    float id;  // masks.exr B: 1 mesh, 2 ground
    int first_row, end_row;
    double noise, threshold, ratio_tolerance;
  };
  for (const Part& p : {Part{"ground", 2.0f, 0, 256, 54.49, 43.7, 0.005},
                        Part{"behind", 2.0f, 120, 180, 56.81, 51.0, 0.005},
                        Part{"front", 2.0f, 180, 256, 53.67, 42.3, 0.005},
                        Part{"mesh", 1.0f, 0, 256, 56.08, 51.5, 0.012}}) {
    const Score s = testing::score_image(cycles, img, peak, region(p.id, p.first_row, p.end_row));
    std::printf(
        "[golden] bunny-bumped-metal-sunset %s, wavelet-lookup: %.2f dB (%.2f dB from "
        "the noise), mean ratio %.4f %.4f %.4f\n",
        p.name, s.psnr, p.noise - s.psnr, s.channel_ratio[0], s.channel_ratio[1],
        s.channel_ratio[2]);
    EXPECT_GE(s.psnr, p.threshold) << p.name;
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(s.channel_ratio[c], 1.0, p.ratio_tolerance) << p.name << " " << c;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenPrt,
                         ::testing::Values(Golden{"sphere-sun", 0.8295, 38.4, 0.005, true},
                                           Golden{"bunny-forest", 1.0665, 47.1, 0.005, true}),
                         [](const ::testing::TestParamInfo<Golden>& i) {
                           std::string n = i.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace trillium
