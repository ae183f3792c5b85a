#include <algorithm>
#include <cmath>

#include "pipeline/metrics/metrics.h"

namespace trillium::metrics {
namespace {

double max_abs_error(const image::Image& t, const image::Image& r, size_t p) {
  double e = 0;
  for (int c = 0; c < 3; ++c) {
    const double tv = t.data[p * t.channels + (t.channels >= 3 ? c : 0)];
    const double rv = r.data[p * r.channels + (r.channels >= 3 ? c : 0)];
    e = std::max(e, std::fabs(tv - rv));
  }
  return e;
}

}  // namespace

glm::vec3 error_colour(double t) {
  // Dark to bright, so the picture reads in grey too: black, purple, red, orange, pale yellow.
  static const glm::vec3 kStops[] = {{0.0f, 0.0f, 0.0f},
                                     {0.32f, 0.06f, 0.50f},
                                     {0.80f, 0.18f, 0.28f},
                                     {0.98f, 0.58f, 0.10f},
                                     {1.0f, 1.0f, 0.78f}};
  if (!(t > 0)) return kStops[0];
  if (t >= 1) return kStops[4];
  const double s = t * 4;
  const int i = std::min(int(s), 3);
  const float f = float(s - i);
  return kStops[i] * (1.0f - f) + kStops[i + 1] * f;
}

double default_error_scale(const image::Image& test, const image::Image& reference,
                           const std::vector<uint8_t>& mask) {
  std::vector<double> e;
  for (size_t p = 0; p < mask.size(); ++p) {
    if (mask[p]) e.push_back(max_abs_error(test, reference, p));
  }
  if (e.empty()) return 1.0;
  const double largest = *std::max_element(e.begin(), e.end());
  const double q = quantile(e, 0.99);
  return q > 0 ? q : (largest > 0 ? largest : 1.0);
}

image::Image error_picture(const image::Image& test, const image::Image& reference,
                           const std::vector<uint8_t>& mask, double scale, const Options& o) {
  const image::Image context =
      image::tonemap_to_display(reference, o.tone_mapper, o.exposure_stops);
  image::Image out(reference.width, reference.height, 3);
  for (size_t p = 0; p < out.pixel_count(); ++p) {
    glm::vec3 c;
    if (mask[p]) {
      c = error_colour(max_abs_error(test, reference, p) / scale);
    } else {
      const float y = 0.2126f * context.data[p * 3] + 0.7152f * context.data[p * 3 + 1] +
                      0.0722f * context.data[p * 3 + 2];
      c = glm::vec3(0.25f * y);
    }
    for (int k = 0; k < 3; ++k) out.data[p * 3 + k] = c[k];
  }
  return out;
}

}  // namespace trillium::metrics
