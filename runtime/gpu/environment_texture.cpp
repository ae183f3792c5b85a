#include "runtime/gpu/environment_texture.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace trillium::gpu {

gl::Texture2D upload_octahedral_environment(int base_size, int mip_count,
                                            std::span<const uint16_t> rgb_half) {
  if (base_size < 1 || (base_size & (base_size - 1)) != 0) {
    throw std::invalid_argument("prefiltered environment: base size " + std::to_string(base_size) +
                                " is not a power of two");
  }
  int full = 1;
  while ((base_size >> full) > 0) ++full;
  if (mip_count < 1 || mip_count > full) {
    throw std::invalid_argument("prefiltered environment: " + std::to_string(mip_count) +
                                " mip levels for base size " + std::to_string(base_size) + " (1.." +
                                std::to_string(full) + ")");
  }
  size_t expected = 0;
  for (int m = 0; m < mip_count; ++m) {
    const size_t n = size_t(std::max(base_size >> m, 1));
    expected += 3 * n * n;
  }
  if (rgb_half.size() != expected) {
    throw std::invalid_argument("prefiltered environment: " + std::to_string(rgb_half.size()) +
                                " halves, expected " + std::to_string(expected));
  }
  gl::Texture2D tex(base_size, base_size, GL_RGB16F, mip_count, "prefiltered environment");
  tex.set_nearest_clamp();
  size_t at = 0;
  for (int m = 0; m < mip_count; ++m) {
    const int n = std::max(base_size >> m, 1);
    tex.upload(m, 0, 0, n, n, GL_RGB, GL_HALF_FLOAT, rgb_half.data() + at);
    at += 3 * size_t(n) * size_t(n);
  }
  return tex;
}

}  // namespace trillium::gpu
