// Image metrics on constructed images with known answers: identical images, a constant offset,
// quantiles against sorting, SSIM against its closed form and a brute-force window sum, the
// mask and coverage rules, the worst pixel's position, the error picture and the JSON.
#include "pipeline/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

namespace trillium::metrics {
namespace {

image::Image random_image(int w, int h, int c, unsigned seed, float lo = 0.05f, float hi = 1.5f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  image::Image img(w, h, c);
  for (float& v : img.data) v = u(rng);
  if (c == 4) {
    for (size_t p = 0; p < img.pixel_count(); ++p) img.data[p * 4 + 3] = 1.0f;
  }
  return img;
}

double sorted_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double rank = q * double(v.size() - 1);
  const size_t lo = size_t(rank);
  return lo + 1 < v.size() ? v[lo] + (rank - lo) * (v[lo + 1] - v[lo]) : v[lo];
}

TEST(Quantile, MatchesSortingWithLinearInterpolation) {
  std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  v = {7};
  EXPECT_DOUBLE_EQ(quantile(v, 0.995), 7.0);
  std::mt19937 rng(9);
  std::lognormal_distribution<double> d;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> x(1 + rng() % 5000);
    for (double& e : x) e = d(rng);
    for (double q : {0.0, 0.25, 0.99, 0.995, 1.0}) {
      std::vector<double> copy = x;
      EXPECT_DOUBLE_EQ(quantile(copy, q), sorted_quantile(x, q)) << x.size() << " " << q;
    }
  }
  v.clear();
  EXPECT_TRUE(std::isnan(quantile(v, 0.5)));
}

TEST(Compare, IdenticalImages) {
  const image::Image a = random_image(40, 30, 3, 1);
  const Report r = compare(a, a);
  EXPECT_EQ(r.pixels, 1200u);
  EXPECT_EQ(r.rmse, 0.0);
  EXPECT_EQ(r.relmse, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr_db));
  EXPECT_TRUE(std::isinf(r.psnr_display_db));
  EXPECT_DOUBLE_EQ(r.ssim, 1.0);
  EXPECT_EQ(r.ssim_pixels, size_t(30 * 20));  // the 11x11 window fits at (40 - 10) x (30 - 10)
  EXPECT_DOUBLE_EQ(r.mean_ratio, 1.0);
  EXPECT_EQ(r.worst.error, 0.0);
  const nlohmann::json j = to_json(r);
  EXPECT_TRUE(j["identical"].get<bool>());
  EXPECT_TRUE(j["psnr_linear"]["db"].is_null());
  EXPECT_EQ(j["ssim"]["value"].get<double>(), 1.0);
}

TEST(Compare, ConstantOffsetHasKnownErrors) {
  const image::Image ref = random_image(64, 48, 3, 2);
  image::Image test = ref;
  const double c = 0.01;
  for (float& v : test.data) v += float(c);
  const Report r = compare(test, ref);
  // (t - r) is c up to float rounding of t, so RMSE = c within 1e-7.
  EXPECT_NEAR(r.rmse, c, 1e-7);
  double sum_r2 = 0, sum_r = 0;
  std::vector<double> values;
  for (float v : ref.data) {
    sum_r2 += double(v) * v;
    sum_r += v;
    values.push_back(v);
  }
  EXPECT_NEAR(r.relmse, ref.data.size() * c * c / sum_r2, 1e-9);
  const double peak = sorted_quantile(values, 0.995);
  EXPECT_DOUBLE_EQ(r.peak, peak);
  EXPECT_NEAR(r.psnr_db, 20 * std::log10(peak / c), 1e-4);
  const double mean_ref = sum_r / double(ref.data.size());
  EXPECT_NEAR(r.mean_reference_rgb, mean_ref, 1e-9);
  EXPECT_NEAR(r.mean_ratio, (mean_ref + c) / mean_ref, 1e-7);
  EXPECT_NEAR(r.worst.error, c, 1e-6);
  EXPECT_LT(r.ssim, 1.0);
  EXPECT_GT(r.ssim, 0.99);  // a small brightness shift barely changes the structure
  // A given peak replaces the percentile.
  Options o;
  o.peak = 2.0;
  EXPECT_NEAR(compare(test, ref, o).psnr_db, 20 * std::log10(2.0 / c), 1e-4);
}

TEST(Compare, DisplayPsnrUsesTheToneMappedSrgbValues) {
  image::Image ref(16, 16, 3), test(16, 16, 3);
  std::fill(ref.data.begin(), ref.data.end(), 0.2f);
  std::fill(test.data.begin(), test.data.end(), 0.3f);
  Options o;
  o.tone_mapper = image::ToneMapper::kLinear;
  const Report r = compare(test, ref, o);
  const double d = image::linear_to_srgb(0.3f) - image::linear_to_srgb(0.2f);
  EXPECT_NEAR(r.psnr_display_db, -20 * std::log10(d), 1e-4);
  // Constant images: SSIM reduces to its luminance term (2 a b + C1) / (a^2 + b^2 + C1).
  const double a = image::linear_to_srgb(0.3f), b = image::linear_to_srgb(0.2f), c1 = 1e-4;
  EXPECT_NEAR(r.ssim, (2 * a * b + c1) / (a * a + b * b + c1), 1e-6);
}

// SSIM at one centre by the definition: the weighted moments over the whole 11x11 window.
double ssim_at(const std::vector<float>& a, const std::vector<float>& b, int w, int x, int y) {
  double g[11], s = 0;
  for (int i = 0; i < 11; ++i) s += g[i] = std::exp(-(i - 5) * (i - 5) / (2 * 1.5 * 1.5));
  double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
  for (int dy = -5; dy <= 5; ++dy) {
    for (int dx = -5; dx <= 5; ++dx) {
      const double wt = g[dx + 5] * g[dy + 5] / (s * s);
      const double u = a[(y + dy) * w + x + dx], v = b[(y + dy) * w + x + dx];
      mx += wt * u, my += wt * v, xx += wt * u * u, yy += wt * v * v, xy += wt * u * v;
    }
  }
  const double c1 = 1e-4, c2 = 9e-4;
  return (2 * mx * my + c1) * (2 * (xy - mx * my) + c2) /
         ((mx * mx + my * my + c1) * (xx - mx * mx + yy - my * my + c2));
}

TEST(Ssim, MatchesBruteForceWindowsAndClosedForms) {
  const int w = 37, h = 23;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<float> a(w * h), b(w * h);
  for (int i = 0; i < w * h; ++i) {
    a[i] = u(rng);
    b[i] = 0.7f * a[i] + 0.3f * u(rng);
  }
  std::vector<uint8_t> mask(w * h, 0);
  double sum = 0;
  size_t n = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      mask[y * w + x] = (x + 2 * y) % 3 != 0;
      if (mask[y * w + x] && x >= 5 && y >= 5 && x < w - 5 && y < h - 5) {
        sum += ssim_at(a, b, w, x, y);
        ++n;
      }
    }
  }
  size_t counted = 0;
  EXPECT_NEAR(ssim(a, b, w, h, mask, &counted), sum / n, 1e-12);
  EXPECT_EQ(counted, n);
  EXPECT_NEAR(ssim(a, a, w, h, {}), 1.0, 1e-12);
  // Contrast reversal around the mean gives a negative structure term.
  std::vector<float> inv(w * h);
  for (int i = 0; i < w * h; ++i) inv[i] = 1.0f - a[i];
  EXPECT_LT(ssim(a, inv, w, h, {}), 0.0);
  // Too small for one window: undefined.
  EXPECT_TRUE(
      std::isnan(ssim(std::vector<float>(100, 0.5f), std::vector<float>(100, 0.5f), 10, 10, {})));
}

TEST(Compare, MaskAndCoverage) {
  const int w = 20, h = 10;
  image::Image ref = random_image(w, h, 4, 5);
  image::Image test = ref;
  // Columns 0-4 miss the geometry in the reference (A = 0), and there the test is far off.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < 5; ++x) {
      ref.at(x, y, 3) = 0.0f;
      for (int c = 0; c < 3; ++c) test.at(x, y, c) += 5.0f;
    }
  }
  // One covered pixel, column 12 of row 3, is off by 0.5 in green.
  test.at(12, 3, 1) += 0.5f;
  Report r = compare(test, ref);
  EXPECT_EQ(r.pixels, size_t(15 * h));
  EXPECT_EQ(r.worst.x, 12);
  EXPECT_EQ(r.worst.y, 3);
  EXPECT_NEAR(r.worst.error, 0.5, 1e-6);
  EXPECT_NEAR(r.worst.test.y - r.worst.reference.y, 0.5, 1e-6);
  EXPECT_NEAR(r.rmse, std::sqrt(0.25 / (3.0 * 15 * h)), 1e-7);
  // Coverage in the test image counts too.
  test.at(12, 3, 3) = 0.0f;
  r = compare(test, ref);
  EXPECT_EQ(r.pixels, size_t(15 * h - 1));
  EXPECT_EQ(r.rmse, 0.0);
  // --include-background compares everything.
  Options o;
  o.include_background = true;
  r = compare(test, ref, o);
  EXPECT_EQ(r.pixels, size_t(w * h));
  EXPECT_NEAR(r.worst.error, 5.0, 1e-5);
  // A mask (its G channel) restricts further: rows 0-4 only.
  image::Image mask(w, h, 3);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < w; ++x) mask.at(x, y, 1) = 1.0f;
  }
  o = {};
  o.mask = &mask;
  r = compare(test, ref, o);
  EXPECT_EQ(r.pixels, size_t(15 * 5 - 1));
  o.mask_channel = 0;  // R is empty
  EXPECT_THROW(compare(test, ref, o), std::invalid_argument);
  // A 1-channel mask uses its only channel whatever mask_channel says.
  image::Image grey(w, h, 1);
  std::fill(grey.data.begin(), grey.data.end(), 1.0f);
  o.mask = &grey;
  o.mask_channel = 3;
  EXPECT_EQ(compare(test, ref, o).pixels, size_t(15 * h - 1));
  // Sizes must agree.
  EXPECT_THROW(compare(random_image(4, 4, 3, 1), random_image(4, 5, 3, 1)), std::invalid_argument);
  image::Image small_mask(3, 3, 1);
  o.mask = &small_mask;
  EXPECT_THROW(compare(test, ref, o), std::invalid_argument);
}

TEST(Compare, GoldenPeakDefinition) {
  // tests/data/golden/README.md states P = 1.0665 (bunny-forest) and 0.8295 (sphere-sun); those
  // are the 99.5th percentiles over every pixel (mask channel R), which this reproduces.
  const std::filesystem::path golden =
      std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden";
  for (const auto& [name, stated] :
       {std::pair{"bunny-forest", 1.0665}, std::pair{"sphere-sun", 0.8295}}) {
    const image::Image ref = image::read_image(golden / name / "cycles.exr");
    const image::Image masks = image::read_image(golden / name / "masks.exr");
    Options o;
    o.mask = &masks;
    o.mask_channel = 0;
    EXPECT_NEAR(compare(ref, ref, o).peak, stated, 5e-5) << name;
    o.mask_channel = 1;  // the interior mask: a smaller peak (see metrics.h)
    EXPECT_LT(compare(ref, ref, o).peak, stated) << name;
  }
}

TEST(ErrorPicture, RampAndBackground) {
  // The ramp gets brighter all the way.
  double prev = -1;
  for (int i = 0; i <= 100; ++i) {
    const glm::vec3 c = error_colour(i / 100.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, prev - 1e-9) << i;
    prev = y;
  }
  EXPECT_EQ(error_colour(0), glm::vec3(0.0f));
  EXPECT_EQ(error_colour(7), error_colour(1));
  image::Image ref(3, 1, 3), test(3, 1, 3);
  std::fill(ref.data.begin(), ref.data.end(), 0.5f);
  test = ref;
  test.at(1, 0, 0) = 1.0f;  // error 0.5 = full scale
  test.at(2, 0, 0) = 0.0f;
  const std::vector<uint8_t> mask = {1, 1, 0};
  EXPECT_DOUBLE_EQ(default_error_scale(test, ref, mask),
                   0.5 * 0.99);  // 99th percentile of {0, 0.5}
  const image::Image pic = error_picture(test, ref, mask, 0.5, {});
  EXPECT_EQ(pic.at(0, 0, 0), 0.0f);
  EXPECT_EQ(glm::vec3(pic.at(1, 0, 0), pic.at(1, 0, 1), pic.at(1, 0, 2)), error_colour(1.0));
  // Outside the mask: grey, a quarter of the reference's display luminance.
  EXPECT_EQ(pic.at(2, 0, 0), pic.at(2, 0, 2));
  EXPECT_GT(pic.at(2, 0, 0), 0.0f);
  EXPECT_LT(pic.at(2, 0, 0), 0.25f);
}

}  // namespace
}  // namespace trillium::metrics
