// The golden scenes of tests/data/golden (README.md there): Blender Cycles' direct-lighting
// renders at 1024 spp with their seed-to-seed noise floor. The reference renders each scene at
// 256 x 256 as two independent halves (seeds 1 and 2) of kSpp samples per pixel together (or the
// scene's own count), and over the interior mask (masks.exr G) checks:
//   - the mean radiance (RGB) is within 0.2% of Cycles';
//   - no bias: PSNR = 20 log10(P / RMSE) of the average of the halves against cycles.exr is at
//     least
//       floor + 10 log10(2 s_c^2 / (s_r^2 + s_c^2)) - 0.5 dB,
//     the PSNR an unbiased render with our noise would score: s_c^2 = RMSE_floor^2 / 2 is
//     Cycles' own noise variance, s_r^2 = mean((a - b)^2) / 4 ours (from the halves a, b);
//     the 0.5 dB (12% of the MSE) is the allowance for bias and for the scatter of these
//     estimates. P is the README's peak (0.8295, 1.0665, 2.998, 1.354), the one its floors were
//     computed with.
//   - equal noise at equal spp: scaled to 1024 spp as 1/spp (pessimistic: Sobol points converge
//     faster), our variance s_r^2 * spp / 1024 would score
//       10 log10(P^2 / (s_r^2 spp / 1024 + s_c^2))
//     against cycles.exr, and that must be within 2 dB of the floor 10 log10(P^2 / (2 s_c^2)).
//     (Measured at 1024 spp, one render against cycles.exr: bunny-forest 46.3 dB, sphere-sun 59.5,
//     bunny-metal-forest 44.5: all above their floors; bunny-bumped-metal-sunset 54.6 dB, its
//     floor 54.8 dB.) On bunny-bumped-metal-sunset, a normal-mapped floor, this checks the normal
//     map's conventions too: with its green channel flipped the reference scores 20.3 dB.
// It also prints the PSNR extrapolated to infinite spp, 20 log10(P / sqrt(MSE - s_r^2)), which
// an exact render would put at floor + 3 dB. TRILLIUM_GOLDEN_SPP overrides kSpp (for reports).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "format/image/image.h"
#include "format/scene/scene.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"

namespace trillium::reference {
namespace {

constexpr int kSpp = 128;

struct Golden {
  const char* name;
  double floor_rmse;  // README: RMSE between two Cycles seeds over the interior mask
  double floor_db;    // README: the same as PSNR
  double peak;        // README: P
  int spp = kSpp;     // samples per pixel, both halves together
};

const Golden kGolden[] = {{"sphere-sun", 0.00114, 57.2, 0.8295},
                          {"bunny-forest", 0.00541, 45.9, 1.0665},
                          {"bunny-metal-forest", 0.0186, 44.1, 2.998},
                          // Its noise falls faster than 1/spp (RMSE 0.0081, 0.0052, 0.0032 at
                          // 128, 256, 512 spp: Sobol points on a smooth glossy floor), so the
                          // 1/spp extrapolation to 1024 spp starts nearer, at 512.
                          {"bunny-bumped-metal-sunset", 0.00247, 54.8, 1.354, 512}};

void PrintTo(const Golden& g, std::ostream* os) {
  *os << g.name;
}

class GoldenScene : public ::testing::TestWithParam<Golden> {};

TEST_P(GoldenScene, WithinCyclesNoise) {
  const Golden& g = GetParam();
  const std::filesystem::path dir =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden" / g.name;
  const scene::Scene desc = scene::load_scene(dir / "scene.json");
  const pipeline::LoadedScene scene = pipeline::import_scene(desc);
  const Lighting lighting = Lighting::load(desc.environment);
  const image::Image cycles = image::read_image(dir / "cycles.exr", false);
  const image::Image masks = image::read_image(dir / "masks.exr", false);

  int spp = g.spp;
  if (const char* s = std::getenv("TRILLIUM_GOLDEN_SPP")) spp = std::max(2, std::atoi(s));
  RenderOptions o;
  o.spp = spp / 2;
  o.seed = 1;
  RenderStats stats;
  const image::Image a = render(scene, lighting, o, &stats);
  o.seed = 2;
  const image::Image b = render(scene, lighting, o);
  ASSERT_EQ(a.width, cycles.width);
  ASSERT_EQ(a.height, cycles.height);

  double se = 0.0, sd = 0.0, sum = 0.0, sum_ref = 0.0;
  size_t n = 0;
  std::vector<float> ref_values;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (masks.at(x, y, 1) < 0.5f) continue;
      for (int c = 0; c < 3; ++c, ++n) {
        const double va = a.at(x, y, c), vb = b.at(x, y, c), r = cycles.at(x, y, c);
        const double v = 0.5 * (va + vb);
        se += (v - r) * (v - r);
        sd += (va - vb) * (va - vb);
        sum += v;
        sum_ref += r;
        ref_values.push_back(float(r));
      }
    }
  ASSERT_GT(n, 0u);
  std::sort(ref_values.begin(), ref_values.end());
  const double p995 = ref_values[size_t(0.995 * double(ref_values.size() - 1))];
  const double mse = se / double(n);
  const double ours = sd / double(n) / 4.0;
  const double theirs = g.floor_rmse * g.floor_rmse / 2.0;
  const double psnr = 10.0 * std::log10(g.peak * g.peak / mse);
  const double expected = g.floor_db + 10.0 * std::log10(2.0 * theirs / (ours + theirs));
  const double threshold = expected - 0.5;
  const double extrapolated =
      mse > ours ? 10.0 * std::log10(g.peak * g.peak / (mse - ours)) : INFINITY;
  const double ratio = sum / sum_ref;
  const double predicted_1024 =
      10.0 * std::log10(g.peak * g.peak / (ours * double(spp) / 1024.0 + theirs));
  std::printf(
      "%s at %d spp (2 x %d), 256x256: PSNR %.2f dB (threshold %.2f: floor %.1f dB + noise "
      "allowance %.2f dB - 0.5); our noise RMSE %.5f vs Cycles' %.5f; noise-free extrapolation "
      "%.2f dB (exact: floor + 3.0 = %.1f dB); mean ratio %.5f; interior 99.5th percentile "
      "%.4f (README P %.4f); predicted at 1024 spp %.2f dB (>= floor - 2 = %.1f); %.2f s per "
      "half, %.3g samples/s\n",
      g.name, spp, spp / 2, psnr, threshold, g.floor_db, expected - g.floor_db, std::sqrt(ours),
      std::sqrt(theirs), extrapolated, g.floor_db + 3.0, ratio, p995, g.peak, predicted_1024,
      g.floor_db - 2.0, stats.seconds, stats.samples_per_second());
  EXPECT_GE(psnr, threshold);
  EXPECT_GE(predicted_1024, g.floor_db - 2.0);
  EXPECT_NEAR(ratio, 1.0, 0.002);
}

INSTANTIATE_TEST_SUITE_P(Golden, GoldenScene, ::testing::ValuesIn(kGolden),
                         [](const ::testing::TestParamInfo<Golden>& i) {
                           std::string n = i.param.name;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// A map-lit scene of our own with no independent render: the golden bunny, glossy
// (metallic-roughness, dielectric, roughness 0.35) on a glossy ground (roughness 0.3), under
// sphere-sun's map (a sky with a 0.5 degree sun baked into 41 texels of 2048 x 1024, so the sun
// is found by the map's importance sampling, as in real maps), rotated 130 degrees; 128 x 128.
// The proxy truth is the reference at 4x the spp (256, seed 10). Two halves of 32 spp (seeds
// 1, 2) must agree with it:
//   - mean ratio within 0.2%;
//   - PSNR against the proxy at least 10 log10(P^2 / (s_r^2 + s_p^2)) - 0.5 dB, the score of an
//     unbiased render: s_r^2 our noise from the halves, s_p^2 <= s_r^2 / 4 the proxy's (1/spp
//     scaling, pessimistic for Sobol points).
TEST(OwnMapScene, UnbiasedAgainstFourTimesTheSamples) {
  const std::filesystem::path golden =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests" / "data" / "golden";
  scene::Scene desc = scene::load_scene(golden / "bunny-forest" / "scene.json");
  desc.environment.file = golden / "sphere-sun" / "sun_sky.exr";
  desc.environment.rotation_deg = 130.0;
  for (auto& [name, m] : desc.materials) {
    m.type = scene::MaterialType::kMetallicRoughness;
    m.metallic = 0.0;
    m.roughness = name == "m" ? 0.35 : 0.3;
  }
  const pipeline::LoadedScene scene = pipeline::import_scene(desc);
  const Lighting lighting = Lighting::load(desc.environment);
  RenderOptions o;
  o.width = o.height = 128;
  o.spp = 256;
  o.seed = 10;
  const image::Image proxy = render(scene, lighting, o);
  o.spp = 32;
  o.seed = 1;
  const image::Image a = render(scene, lighting, o);
  o.seed = 2;
  const image::Image b = render(scene, lighting, o);
  image::Image avg = a;
  for (size_t i = 0; i < avg.data.size(); ++i) avg.data[i] = 0.5f * (a.data[i] + b.data[i]);

  const NoiseEstimate noise = estimate_noise(a, b);
  double se = 0.0, sum = 0.0, sum_proxy = 0.0;
  size_t n = 0;
  for (int y = 0; y < avg.height; ++y)
    for (int x = 0; x < avg.width; ++x) {
      if (!(a.at(x, y, 3) > 0.0f && b.at(x, y, 3) > 0.0f)) continue;
      for (int c = 0; c < 3; ++c, ++n) {
        const double d = double(avg.at(x, y, c)) - proxy.at(x, y, c);
        se += d * d;
        sum += avg.at(x, y, c);
        sum_proxy += proxy.at(x, y, c);
      }
    }
  ASSERT_EQ(n, noise.values);
  const double ours = noise.rmse * noise.rmse;
  const double psnr = 10.0 * std::log10(noise.peak * noise.peak / (se / double(n)));
  const double expected = 10.0 * std::log10(noise.peak * noise.peak / (1.25 * ours));
  std::printf(
      "own map scene, 64 spp (2 x 32) against 256 spp: PSNR %.2f dB (unbiased: >= %.2f "
      "- 0.5); own noise %.2f dB; mean ratio %.5f\n",
      psnr, expected, noise.psnr_db, sum / sum_proxy);
  EXPECT_GE(psnr, expected - 0.5);
  EXPECT_NEAR(sum / sum_proxy, 1.0, 0.002);
}

}  // namespace
}  // namespace trillium::reference
