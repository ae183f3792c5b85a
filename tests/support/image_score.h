// Scoring a render against a reference image over a set of pixels: the accuracy protocol's PSNR
// (peak over RMSE of R, G, B) and mean ratios (docs/design.md §6). Header-only, for the tests
// that score against the goldens and against `trillium reference`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "format/image/image.h"

namespace trillium::testing {

struct ImageScore {
  double psnr = 0, ratio = 0;           // ratio: summed R + G + B against the reference's
  double channel_ratio[3] = {0, 0, 0};  // each channel's mean against the reference's
};

// `img` against `ref` over the pixels where in(x, y) holds, with peak `peak`.
template <class In>
ImageScore score_image(const image::Image& ref, const image::Image& img, double peak, In in) {
  double se = 0, sum[3] = {0, 0, 0}, sum_ref[3] = {0, 0, 0};
  size_t n = 0;
  for (int y = 0; y < ref.height; ++y) {
    for (int x = 0; x < ref.width; ++x) {
      if (!in(x, y)) continue;
      for (int c = 0; c < 3; ++c, ++n) {
        const double v = img.at(x, y, c), r = ref.at(x, y, c);
        se += (v - r) * (v - r);
        sum[c] += v;
        sum_ref[c] += r;
      }
    }
  }
  ImageScore s;
  s.psnr = 20.0 * std::log10(peak / std::sqrt(se / double(std::max<size_t>(n, 1))));
  s.ratio = (sum[0] + sum[1] + sum[2]) / (sum_ref[0] + sum_ref[1] + sum_ref[2]);
  for (int c = 0; c < 3; ++c) s.channel_ratio[c] = sum[c] / sum_ref[c];
  return s;
}

// The 99.5th percentile of an image's R, G, B values over the pixels where in(x, y) holds (the
// goldens' peak); 1 over no pixels.
template <class In>
double peak_over(const image::Image& img, In in) {
  std::vector<float> v;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (in(x, y))
        for (int c = 0; c < 3; ++c) v.push_back(img.at(x, y, c));
  std::sort(v.begin(), v.end());
  return v.empty() ? 1.0 : double(v[size_t(0.995 * double(v.size() - 1))]);
}

}  // namespace trillium::testing
