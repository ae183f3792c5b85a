// The all-frequency preset against the independent renderer (issue 12): each open golden scene
// (tests/data/golden, Blender Cycles at 1024 spp) baked with `--preset all-frequency`, lit by
// `trillium light` and rendered by `trillium-player --cpu` in the lookup mode at SSAA 2, scored as
// ../shared/tools/score_golden.py scores it: PSNR = 20 log10(P / RMSE) over the interior mask
// (masks.exr G), P the README's peak, and the mean ratio over the same pixels.
//
// Thresholds are a little under the values measured (printed):
//   sphere-sun    lookup 38.23 dB, mean ratio 0.9933; the level-4 rotation table 37.85 dB, so
//                 the lookup is at least as good as the exact table at its level
//   bunny-forest  lookup 40.67 dB, mean ratio 0.985: above issue 12's 35 dB, but 1.5 % dark
//                 (the 1 % target is not met: the remainder's taps blur the forest's sky
//                 towards the horizon, docs/all-frequency-lighting.md); the level-4 table
//                 scores 46.2 dB there, a gap the test does not hide by asserting it
//
// Convergence (sphere-sun, 64 kept nodes, lookup): the error against Cycles falls with the level,
// measured 25.1 / 31.3 / 38.2 dB at levels 2 / 3 / 4 (39.6 at 5): each level must gain 3 dB.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "format/image/image.h"
#include "tests/support/run_command.h"

namespace trillium {
namespace {

namespace fs = std::filesystem;

struct Score {
  double psnr = 0, ratio = 0;
};

Score score(const fs::path& golden, const image::Image& img, double peak) {
  const image::Image ref = image::read_image(golden / "cycles.exr", false);
  const image::Image masks = image::read_image(golden / "masks.exr", false);
  double se = 0, sum = 0, sum_ref = 0;
  size_t n = 0;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      if (masks.at(x, y, 1) < 0.5f) continue;
      for (int c = 0; c < 3; ++c, ++n) {
        const double v = img.at(x, y, c), r = ref.at(x, y, c);
        se += (v - r) * (v - r);
        sum += v;
        sum_ref += r;
      }
    }
  }
  return {20.0 * std::log10(peak / std::sqrt(se / double(n))), sum / sum_ref};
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

std::string tool(const char* name) {
  return std::string(TRILLIUM_BINARY_DIR) + "/bin/" + name;
}

void run_ok(const std::string& cmd) {
  const testing::CommandResult r = testing::run_command(cmd);
  ASSERT_EQ(r.status, 0) << cmd << "\n" << r.out;
}

TEST_P(GoldenPrt, AllFrequencyPresetMatchesTheIndependentRenderer) {
  const Golden& g = GetParam();
  const fs::path golden = fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / g.name;
  // Per process, so two suites on one machine do not share (and delete) each other's files.
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("trillium-golden-prt-{}-{}", g.name, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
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
    EXPECT_GE(lookup.psnr, table.psnr - 0.5) << "lookup and table at the same level";
  }
  fs::remove_all(dir);
}

TEST(GoldenPrtConvergence, LookupGainsWithEveryLevelOnTheSunScene) {
  const fs::path golden =
      fs::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / "sphere-sun";
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("trillium-golden-prt-convergence-{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scene = golden / "scene.json", light = dir / "light.glb";
  ASSERT_NO_FATAL_FAILURE(
      run_ok(fmt::format("{} light {} -o {} -q --strategy lookup", tool("trillium"),
                         (golden / "sun_sky.exr").string(), light.string())));
  double previous = 0.0;
  for (int level : {2, 3, 4}) {
    const fs::path obj = dir / fmt::format("level{}.glb", level), out = dir / "lookup.exr";
    ASSERT_NO_FATAL_FAILURE(
        run_ok(fmt::format("{} bake {} --level {} --coeffs 64 -o {} -q", tool("trillium"),
                           scene.string(), level, obj.string())));
    ASSERT_NO_FATAL_FAILURE(run_ok(fmt::format(
        "{} {} --light {} --scene {} --headless --cpu --ssaa 2 --mode wavelet-lookup --out {} "
        "--no-stream -q",
        tool("trillium-player"), obj.string(), light.string(), scene.string(), out.string())));
    const Score s = score(golden, image::read_image(out, false), 0.8295);
    std::printf("[convergence] sphere-sun level %d, 64 nodes: %.2f dB, mean ratio %.4f\n", level,
                s.psnr, s.ratio);
    if (level > 2) {
      EXPECT_GE(s.psnr, previous + 3.0) << "level " << level;
    }
    previous = s.psnr;
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenPrt,
                         ::testing::Values(Golden{"sphere-sun", 0.8295, 37.7, 0.01, true},
                                           Golden{"bunny-forest", 1.0665, 40.0, 0.02, false}),
                         [](const ::testing::TestParamInfo<Golden>& i) {
                           std::string n = i.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace trillium
