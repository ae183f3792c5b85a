// render_to_noise and estimate_noise (pipeline/reference/renderer.h): the noise the reference
// reports of itself is the noise it has, and it stops where it was told to.
#include <cmath>
#include <cstring>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"
#include "tests/pipeline/reference/test_scenes.h"

namespace trillium::reference {
namespace {

// A sphere and a box on a ground under a map with a bright patch (no sun, no constant): soft
// and sharp-ish shadows and texel detail, so the noise is that of a map-lit scene.
pipeline::LoadedScene map_scene() {
  testing::SceneBuilder b;
  b.add_mesh(testing::make_sphere({0, 0.5, 0}, 0.5, 3, true), b.add_lambert(glm::dvec3(0.8)));
  b.add_mesh(testing::make_box({0.6, 0.0, -0.4}, {1.0, 0.7, 0.0}), b.add_lambert({0.3, 0.6, 0.9}));
  b.add_mesh(testing::make_horizontal_quad(-20, 20, -20, 20, 0.0), b.add_lambert(glm::dvec3(0.5)));
  b.scene.desc.camera.position = {-1.2, 1.5, 2.6};
  b.scene.desc.camera.target = {0.2, 0.35, 0.0};
  b.scene.desc.camera.fov_y_deg = 45.0;
  b.scene.desc.width = b.scene.desc.height = 24;
  return std::move(b.scene);
}

Lighting map_lighting() {
  auto map = std::make_shared<image::Image>(64, 32, 3);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c)
        map->at(x, y, c) = float((y < 16 ? 1.0 : 0.1) * (0.4 + u(rng)) * (c == 2 ? 1.3 : 1.0));
  for (int y = 5; y < 8; ++y)
    for (int x = 40; x < 43; ++x)
      for (int c = 0; c < 3; ++c) map->at(x, y, c) = 60.0f;
  return Lighting(scene::Environment{}, map);
}

// RMSE over covered pixels, RGB.
double rmse(const image::Image& a, const image::Image& b) {
  double s = 0.0;
  size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (!(a.at(x, y, 3) > 0.0f && b.at(x, y, 3) > 0.0f)) continue;
      for (int c = 0; c < 3; ++c, ++n) s += std::pow(double(a.at(x, y, c)) - b.at(x, y, c), 2);
    }
  return std::sqrt(s / double(n));
}

// Two images of a known value plus independent Gaussian noise of deviation sigma: the average's
// noise is sigma / sqrt(2), and P is the 99.5th percentile of the values.
TEST(EstimateNoise, HalvesOfKnownNoise) {
  image::Image a(200, 100, 4), b(200, 100, 4);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 200; ++x) {
      for (int c = 0; c < 3; ++c) {
        const double v = 0.5 + 0.5 * double(x) / 199.0;  // 0.5 .. 1.0
        a.at(x, y, c) = float(v + noise(rng));
        b.at(x, y, c) = float(v + noise(rng));
      }
      a.at(x, y, 3) = b.at(x, y, 3) = x < 199 ? 1.0f : 0.0f;  // the last column is not covered
    }
  const NoiseEstimate e = estimate_noise(a, b);
  EXPECT_EQ(e.values, size_t(199 * 100 * 3));
  EXPECT_NEAR(e.rmse, 0.01 / std::sqrt(2.0), 0.01 / std::sqrt(2.0) * 0.02);
  EXPECT_NEAR(e.peak, 0.5 + 0.5 * 0.995 * 198.0 / 199.0, 0.005);
  EXPECT_NEAR(e.psnr_db, 20.0 * std::log10(e.peak / e.rmse), 1e-9);
  EXPECT_THROW(estimate_noise(a, image::Image(10, 10, 4)), std::invalid_argument);

  // A mask keeps its pixels alone: here the left half (values 0.5 .. 0.75), where a's top half
  // gets 3 sigma more noise. a - b then has variance 11 sigma^2 there and 2 sigma^2 below, so the
  // average's RMSE over the mask is sqrt((11 + 2) / 2) sigma / 2.
  image::Image m(200, 100, 1);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      m.at(x, y, 0) = 1.0f;
      if (y < 50)
        for (int c = 0; c < 3; ++c) a.at(x, y, c) += float(3.0 * noise(rng));
    }
  const NoiseEstimate h = estimate_noise(a, b, &m);
  EXPECT_EQ(h.values, size_t(100 * 100 * 3));
  const double want = std::sqrt((11.0 + 2.0) / 2.0) * 0.01 / 2.0;
  EXPECT_NEAR(h.rmse, want, want * 0.03);
  EXPECT_NEAR(h.peak, 0.5 + 0.25 * 0.995, 0.02);
  EXPECT_THROW(estimate_noise(a, b, &a), std::invalid_argument);
}

// Renders of map_scene() under map_lighting() to a noise target.
class RenderToNoise : public ::testing::Test {
 protected:
  NoiseRender render(uint64_t seed, const NoiseTarget& target, int threads = 0) const {
    RenderOptions o;
    o.seed = seed;
    o.threads = threads;
    return render_to_noise(scene_, lighting_, o, target);
  }
  const pipeline::LoadedScene scene_ = map_scene();
  const Lighting lighting_ = map_lighting();
};

// The estimate is the noise the image has: against a 4096-spp render (whose own variance is
// subtracted, estimated from its halves), the image's true RMSE is within 15% of the estimate.
// It stops at the target, at most one doubling past it.
TEST_F(RenderToNoise, ReachesTheTargetAndTheEstimateIsTrue) {
  NoiseTarget t;
  t.psnr_db = 32.0;
  const NoiseRender r = render(5, t);
  ASSERT_TRUE(r.reached);
  EXPECT_GE(r.noise.psnr_db, t.psnr_db);
  EXPECT_LT(r.noise.psnr_db, t.psnr_db + 5.0);  // one doubling: +3 dB at 1/spp, +4.5 at 1/spp^1.5
  EXPECT_GT(r.passes, 2);

  NoiseTarget converged;
  converged.psnr_db = 1000.0;
  converged.max_spp = 4096;
  const NoiseRender truth = render(77, converged);
  ASSERT_EQ(truth.stats.spp, 4096);
  const double measured = rmse(r.image, truth.image);
  const double true_rmse =
      std::sqrt(std::max(0.0, measured * measured - truth.noise.rmse * truth.noise.rmse));
  std::printf(
      "target %.1f dB at %d spp (%d passes): estimated RMSE %.5f (%.2f dB), true %.5f; "
      "truth's own noise %.6f\n",
      t.psnr_db, r.stats.spp, r.passes, r.noise.rmse, r.noise.psnr_db, true_rmse, truth.noise.rmse);
  EXPECT_NEAR(true_rmse / r.noise.rmse, 1.0, 0.15);
}

// Stopping on the PSNR target is as deterministic as a fixed spp: same bytes for 1 and 2
// threads. max_spp caps it.
TEST_F(RenderToNoise, DeterministicAndCapped) {
  NoiseTarget t;
  t.psnr_db = 28.0;
  const NoiseRender a = render(9, t, 1);
  const NoiseRender b = render(9, t, 2);
  ASSERT_EQ(a.stats.spp, b.stats.spp);
  EXPECT_EQ(
      std::memcmp(a.image.data.data(), b.image.data.data(), a.image.data.size() * sizeof(float)),
      0);
  t.psnr_db = 1000.0;
  t.max_spp = 24;
  const NoiseRender c = render(9, t);
  EXPECT_FALSE(c.reached);
  EXPECT_EQ(c.stats.spp, 24);
}

// With only a time budget it stops on time, before the spp cap, and says the target (none) was
// not reached; with neither it refuses.
TEST_F(RenderToNoise, StopsOnTime) {
  NoiseTarget t;
  t.seconds = 0.2;
  t.max_spp = 1 << 24;
  const NoiseRender r = render(0, t);
  EXPECT_FALSE(r.reached);
  EXPECT_LT(r.stats.spp, t.max_spp);
  EXPECT_GT(r.noise.psnr_db, 0.0);
  EXPECT_THROW(render(0, NoiseTarget{}), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::reference
