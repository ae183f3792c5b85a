#include "pipeline/material/texture.h"

#include <cmath>

namespace trillium::material {
namespace {

glm::dvec4 texel(const image::Image& img, int x, int y) {
  const float* p = &img.data[(size_t(y) * img.width + x) * img.channels];
  switch (img.channels) {
    case 1:
      return {p[0], p[0], p[0], 1.0};
    case 2:
      return {p[0], p[0], p[0], p[1]};
    case 3:
      return {p[0], p[1], p[2], 1.0};
    default:
      return {p[0], p[1], p[2], p[3]};
  }
}

int wrap(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

glm::dvec4 sample_bilinear(const image::Image& img, const glm::dvec2& uv) {
  if (img.width <= 0 || img.height <= 0) return glm::dvec4(0.0);
  // Reduce to one period first so large coordinates keep their precision.
  const double u = uv.x - std::floor(uv.x), v = uv.y - std::floor(uv.y);
  const double x = u * img.width - 0.5, y = v * img.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const int x0 = wrap(int(fx), img.width), x1 = wrap(int(fx) + 1, img.width);
  const int y0 = wrap(int(fy), img.height), y1 = wrap(int(fy) + 1, img.height);
  return (1.0 - ty) * ((1.0 - tx) * texel(img, x0, y0) + tx * texel(img, x1, y0)) +
         ty * ((1.0 - tx) * texel(img, x0, y1) + tx * texel(img, x1, y1));
}

}  // namespace trillium::material
