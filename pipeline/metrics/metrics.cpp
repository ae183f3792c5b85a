#include "pipeline/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

namespace trillium::metrics {
namespace {

void check_channels(const image::Image& img, const char* what) {
  if (img.channels != 1 && img.channels != 3 && img.channels != 4) {
    throw std::invalid_argument(std::string(what) + " has " + std::to_string(img.channels) +
                                " channels (expected 1, 3 or 4)");
  }
}

glm::dvec3 rgb(const image::Image& img, size_t p) {
  const float* v = &img.data[p * img.channels];
  return img.channels >= 3 ? glm::dvec3(v[0], v[1], v[2]) : glm::dvec3(v[0]);
}

}  // namespace

std::vector<uint8_t> compare_mask(const image::Image& test, const image::Image& reference,
                                  const Options& o) {
  check_channels(test, "the test image");
  check_channels(reference, "the reference image");
  if (test.width != reference.width || test.height != reference.height) {
    throw std::invalid_argument("image sizes differ: test " + std::to_string(test.width) + "x" +
                                std::to_string(test.height) + ", reference " +
                                std::to_string(reference.width) + "x" +
                                std::to_string(reference.height));
  }
  const size_t n = reference.pixel_count();
  std::vector<uint8_t> m(n, 1);
  if (o.mask) {
    const image::Image& mask = *o.mask;
    if (mask.width != reference.width || mask.height != reference.height) {
      throw std::invalid_argument("the mask is " + std::to_string(mask.width) + "x" +
                                  std::to_string(mask.height) + ", the images " +
                                  std::to_string(reference.width) + "x" +
                                  std::to_string(reference.height));
    }
    const int c = mask.channels == 1 ? 0 : o.mask_channel;
    if (c < 0 || c >= mask.channels) {
      throw std::invalid_argument("the mask has no channel " + std::to_string(o.mask_channel) +
                                  " (it has " + std::to_string(mask.channels) + ")");
    }
    for (size_t p = 0; p < n; ++p) m[p] = mask.data[p * mask.channels + c] > 0.5f;
  }
  if (!o.include_background) {
    for (const image::Image* img : {&test, &reference}) {
      if (img->channels != 4) continue;
      for (size_t p = 0; p < n; ++p) {
        if (!(img->data[p * 4 + 3] > 0.0f)) m[p] = 0;
      }
    }
  }
  return m;
}

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double rank = std::clamp(q, 0.0, 1.0) * double(v.size() - 1);
  const size_t lo = size_t(std::floor(rank));
  std::nth_element(v.begin(), v.begin() + lo, v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + lo + 1, v.end());  // the next order statistic
  return a + (rank - double(lo)) * (b - a);
}

Report compare(const image::Image& test, const image::Image& reference, const Options& o) {
  const std::vector<uint8_t> mask = compare_mask(test, reference, o);
  Report r;
  r.width = reference.width;
  r.height = reference.height;
  r.tone_mapper = o.tone_mapper;
  r.exposure_stops = o.exposure_stops;
  const size_t n = reference.pixel_count();
  for (uint8_t m : mask) r.pixels += m;
  if (r.pixels == 0)
    throw std::invalid_argument(
        "no pixel to compare: the mask and the coverage exclude every pixel");

  const image::Image dt = image::tonemap_to_display(test, o.tone_mapper, o.exposure_stops);
  const image::Image dr = image::tonemap_to_display(reference, o.tone_mapper, o.exposure_stops);
  double se = 0, sr2 = 0, sed = 0;
  glm::dvec3 st(0.0), sr(0.0);
  std::vector<double> ref_values;
  ref_values.reserve(r.pixels * 3);
  for (size_t p = 0; p < n; ++p) {
    if (!mask[p]) continue;
    const glm::dvec3 t = rgb(test, p), f = rgb(reference, p);
    const glm::dvec3 d = t - f;
    se += glm::dot(d, d);
    sr2 += glm::dot(f, f);
    st += t;
    sr += f;
    for (int c = 0; c < 3; ++c) {
      ref_values.push_back(f[c]);
      const double dd = double(dt.data[p * 3 + c]) - double(dr.data[p * 3 + c]);
      sed += dd * dd;
    }
    const double worst = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    if (worst > r.worst.error || r.worst.x < 0) {
      r.worst = {int(p % reference.width), int(p / reference.width), worst, t, f};
    }
  }
  const double count = 3.0 * double(r.pixels);
  r.mse = se / count;
  r.rmse = std::sqrt(r.mse);
  r.relmse = sr2 > 0 ? se / sr2 : (se > 0 ? std::numeric_limits<double>::infinity() : 0.0);
  r.peak_given = o.peak > 0;
  r.peak = r.peak_given ? o.peak : quantile(ref_values, 0.995);
  r.psnr_db =
      r.mse > 0 ? 20.0 * std::log10(r.peak / r.rmse) : std::numeric_limits<double>::infinity();
  r.mse_display = sed / count;
  r.psnr_display_db = r.mse_display > 0 ? -10.0 * std::log10(r.mse_display)
                                        : std::numeric_limits<double>::infinity();
  r.mean_test = st / double(r.pixels);
  r.mean_reference = sr / double(r.pixels);
  r.mean_test_rgb = (r.mean_test.x + r.mean_test.y + r.mean_test.z) / 3.0;
  r.mean_reference_rgb = (r.mean_reference.x + r.mean_reference.y + r.mean_reference.z) / 3.0;
  r.mean_ratio = r.mean_test_rgb / r.mean_reference_rgb;

  auto luminance = [](const image::Image& d) {
    std::vector<float> y(d.pixel_count());
    for (size_t p = 0; p < y.size(); ++p) {
      y[p] = 0.2126f * d.data[p * 3] + 0.7152f * d.data[p * 3 + 1] + 0.0722f * d.data[p * 3 + 2];
    }
    return y;
  };
  r.ssim =
      ssim(luminance(dt), luminance(dr), reference.width, reference.height, mask, &r.ssim_pixels);
  return r;
}

}  // namespace trillium::metrics
