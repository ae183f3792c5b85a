#include "pipeline/sweep/mask.h"

#include <stdexcept>
#include <vector>

namespace trillium::sweep {

image::Image interior_mask(const image::Image& coverage, int erode) {
  if (coverage.channels != 4)
    throw std::invalid_argument("interior_mask: the coverage image has no A channel");
  if (erode < 0) throw std::invalid_argument("interior_mask: a negative erosion");
  const int w = coverage.width, h = coverage.height;
  std::vector<uint8_t> in(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      in[size_t(y) * size_t(w) + size_t(x)] = coverage.at(x, y, 3) >= 1.0f;
  // One 4-neighbour step per round; the image's border counts as outside.
  for (int step = 0; step < erode; ++step) {
    std::vector<uint8_t> next(in.size(), 0);
    for (int y = 1; y + 1 < h; ++y) {
      for (int x = 1; x + 1 < w; ++x) {
        const size_t i = size_t(y) * size_t(w) + size_t(x);
        next[i] = in[i] && in[i - 1] && in[i + 1] && in[i - size_t(w)] && in[i + size_t(w)];
      }
    }
    in.swap(next);
  }
  image::Image mask(w, h, 1);
  for (size_t i = 0; i < in.size(); ++i) mask.data[i] = in[i] ? 1.0f : 0.0f;
  return mask;
}

size_t mask_pixels(const image::Image& mask) {
  size_t n = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) n += mask.at(x, y, 0) > 0.5f;
  return n;
}

}  // namespace trillium::sweep
