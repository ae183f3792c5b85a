// SSIM (Wang, Bovik, Sheikh, Simoncelli 2004) with the paper's Gaussian window, computed with
// separable filtering of x, y, x^2, y^2 and xy over the positions where the window fits
// ("valid" filtering, as the authors' reference code does), in double.
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pipeline/metrics/metrics.h"

namespace trillium::metrics {
namespace {

constexpr int kRadius = 5;  // 11 x 11
constexpr double kSigma = 1.5;
constexpr double kC1 = 0.01 * 0.01, kC2 = 0.03 * 0.03;  // (K L)^2 with L = 1

}  // namespace

double ssim(const std::vector<float>& a, const std::vector<float>& b, int width, int height,
            const std::vector<uint8_t>& mask, size_t* counted) {
  const size_t n = size_t(width) * height;
  if (a.size() != n || b.size() != n || (!mask.empty() && mask.size() != n)) {
    throw std::invalid_argument("ssim: sizes differ");
  }
  double w[2 * kRadius + 1], total = 0;
  for (int i = -kRadius; i <= kRadius; ++i)
    total += w[i + kRadius] = std::exp(-0.5 * i * i / (kSigma * kSigma));
  for (double& v : w) v /= total;

  // Horizontal pass for the five moments, then vertical at each centre of the valid region.
  const int cols = width - 2 * kRadius;
  if (counted) *counted = 0;
  if (cols <= 0 || height - 2 * kRadius <= 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> h(size_t(5) * cols * height);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < cols; ++x) {
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = 0; k <= 2 * kRadius; ++k) {
        const size_t p = size_t(y) * width + x + k;
        const double u = a[p], v = b[p];
        m[0] += w[k] * u;
        m[1] += w[k] * v;
        m[2] += w[k] * u * u;
        m[3] += w[k] * v * v;
        m[4] += w[k] * u * v;
      }
      for (int c = 0; c < 5; ++c) h[(size_t(c) * height + y) * cols + x] = m[c];
    }
  }
  double sum = 0;
  size_t count = 0;
  for (int y = kRadius; y < height - kRadius; ++y) {
    for (int x = kRadius; x < width - kRadius; ++x) {
      if (!mask.empty() && !mask[size_t(y) * width + x]) continue;
      double m[5] = {0, 0, 0, 0, 0};
      for (int k = 0; k <= 2 * kRadius; ++k) {
        for (int c = 0; c < 5; ++c)
          m[c] += w[k] * h[(size_t(c) * height + y - kRadius + k) * cols + x - kRadius];
      }
      const double mx = m[0], my = m[1];
      const double vx = m[2] - mx * mx, vy = m[3] - my * my, cxy = m[4] - mx * my;
      sum +=
          ((2 * mx * my + kC1) * (2 * cxy + kC2)) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
      ++count;
    }
  }
  if (counted) *counted = count;
  return count ? sum / double(count) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace trillium::metrics
