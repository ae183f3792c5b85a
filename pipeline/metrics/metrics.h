// Image comparison: the numbers `trillium compare` reports and the sweep reuses.
//
// Inputs: two linear images of the same size (1, 3 or 4 channels; 1 is read as grey, a 4th
// channel is coverage). Which pixels count (the mask M):
//   - with Options::mask, the pixels whose mask value (channel mask_channel, or the only channel
//     of a 1-channel mask) is > 0.5;
//   - unless include_background, only pixels with coverage A > 0 in every input that has an A
//     channel (a pixel that misses the geometry is not compared).
// Every statistic is over the RGB values of the pixels in M (3 values per pixel):
//   MSE      = mean (t - r)^2                      RMSE = sqrt(MSE)
//   relMSE   = sum (t - r)^2 / sum r^2             (one ratio over the whole mask)
//   PSNR     = 20 log10(P / RMSE), P = the 99.5th percentile of the reference's RGB values
//              over M (linear interpolation between order statistics, as tests/data/golden's
//              README defines it), or Options::peak when given. (The P values that README
//              states, 0.8295 and 1.0665, are the percentiles over every pixel, not over the
//              interior mask, which gives 0.7829 and 1.0250: pass them as `peak` to reproduce
//              its noise floors.)
//   PSNR_d   = 10 log10(1 / MSE_d) on the display images (tone mapper + exposure, then sRGB,
//              values in [0, 1], not quantised)
//   SSIM     = Wang et al. 2004 on the display images' luminance Y' = 0.2126 R' + 0.7152 G' +
//              0.0722 B': 11x11 Gaussian window (sigma 1.5, normalised), K1 = 0.01, K2 = 0.03,
//              L = 1, no downsampling; the SSIM map is defined where the whole window lies inside
//              the image, and averaged over the pixels of M where it is defined
//   worst    = the pixel with the largest max_c |t - r|
//   mean     = mean over M of (R + G + B) / 3, for each image; ratio = test / reference
// PSNR is +infinity when the images agree exactly (MSE = 0).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "format/image/tonemap.h"

namespace trillium::metrics {

struct Options {
  const image::Image* mask = nullptr;  // optional
  int mask_channel = 1;                // 0..3 = R G B A (ignored for a 1-channel mask)
  bool include_background = false;     // true: ignore the coverage channels
  image::ToneMapper tone_mapper = image::ToneMapper::kPbrNeutral;
  double exposure_stops = 0.0;
  double peak = 0.0;  // > 0: the PSNR peak P; 0: the 99.5th percentile above
};

struct WorstPixel {
  int x = -1, y = -1;  // column, row (row 0 at the top)
  double error = 0.0;  // max_c |t - r|
  glm::dvec3 test{0.0}, reference{0.0};
};

struct Report {
  int width = 0, height = 0;
  size_t pixels = 0;  // pixels in M
  double mse = 0, rmse = 0, relmse = 0;
  double peak = 0;          // P
  bool peak_given = false;  // P came from Options::peak
  double psnr_db = 0;       // linear, against P
  double mse_display = 0, psnr_display_db = 0;
  double ssim = 0;
  size_t ssim_pixels = 0;  // pixels of M where the SSIM map is defined
  WorstPixel worst;
  glm::dvec3 mean_test{0.0}, mean_reference{0.0};  // per channel
  double mean_test_rgb = 0, mean_reference_rgb = 0, mean_ratio = 0;
  image::ToneMapper tone_mapper = image::ToneMapper::kPbrNeutral;
  double exposure_stops = 0;
};

// Which pixels count (1) and which do not (0), row-major. Throws std::invalid_argument when the
// sizes differ or a channel count is not 1, 3 or 4.
std::vector<uint8_t> compare_mask(const image::Image& test, const image::Image& reference,
                                  const Options& o);

// All metrics. Throws std::invalid_argument for mismatched images or an empty mask.
Report compare(const image::Image& test, const image::Image& reference, const Options& o = {});

// The q-quantile (q in [0, 1]) with linear interpolation between order statistics: rank
// q (n - 1) (numpy's default). Reorders `values`. NaN for an empty list.
double quantile(std::vector<double>& values, double q);

// Mean SSIM of two single-channel images (values nominally in [0, 1]) over the masked pixels
// where the 11x11 window fits; mask may be empty (every pixel). Sets *counted when not null.
double ssim(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
            const std::vector<uint8_t>& mask, size_t* counted = nullptr);

// The false-colour picture of max_c |t - r|: 0 black, through purple, red and orange, to pale
// yellow at `scale` and above; pixels outside M show the reference's display luminance at a
// quarter of its brightness, in grey. Display values (write with image::write_png).
image::Image error_picture(const image::Image& test, const image::Image& reference,
                           const std::vector<uint8_t>& mask, double scale, const Options& o);
// The default `scale` of error_picture: the 99th percentile of max_c |t - r| over M (so a few
// outliers do not darken the rest), or the largest error when that is 0, or 1 when both are 0.
double default_error_scale(const image::Image& test, const image::Image& reference,
                           const std::vector<uint8_t>& mask);
// The colour of error e / scale in [0, 1] on that ramp.
glm::vec3 error_colour(double t);

// The report as JSON (PSNR of identical images as null, with "identical": true).
nlohmann::json to_json(const Report& r);

}  // namespace trillium::metrics
