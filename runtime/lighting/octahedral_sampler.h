// CPU mirror of shaders/octahedral_map.glsl: filtered lookups of a prefiltered equal-area
// octahedral RGB mip chain (format/conventions/octahedral_map.h; the format's
// PrefilteredEnvironment), in float with the shader's formulas and operation order, so GL and
// CPU evaluators of the per-pixel lookup strategy see the same lighting.
//
// Layout: level m is n_m x n_m texels, n_m = max(N >> m, 1), N = base_size (a power of two),
// row-major with rows in order of increasing v (texel (i, j) at index j * n_m + i). A full chain
// has log2(N) + 1 levels; each coarser texel is the mean of the 2 x 2 it covers, which for an
// equal-area map is the exact mean radiance over its solid angle.
//
//   texel(level, i, j)       with the seam rules for i, j in [-1, n]
//   bilinear(level, uv)      texel centres at ((i + 0.5) / n, (j + 0.5) / n), uv clamped to [0,1]
//   trilinear(uv, lod)       lod clamped to [0, levels - 1]
//   lod(solid_angle)         0.5 log2(omega N^2 / 4 pi): the level whose texels have that solid
//                            angle
//   mean(dir, solid_angle)   trilinear at dir's uv and lod(solid_angle): the lookup strategy's
//                            estimate of L's mean over a region of that solid angle around dir
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/packing.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "format/conventions/octahedral_map.h"

namespace trillium::lighting {

class OctahedralMipChain {
 public:
  OctahedralMipChain() = default;

  // A full chain from base texels (N x N, N a power of two) by 2 x 2 means (in double, rounded
  // once to float per texel).
  static OctahedralMipChain from_base(int base_size, std::span<const glm::vec3> base) {
    check_size(base_size);
    if (base.size() != size_t(base_size) * size_t(base_size)) {
      throw std::invalid_argument("OctahedralMipChain: " + std::to_string(base.size()) +
                                  " base texels for a " + std::to_string(base_size) + "^2 map");
    }
    OctahedralMipChain c;
    c.base_size_ = base_size;
    c.levels_.emplace_back(base.begin(), base.end());
    for (int n = base_size / 2; n >= 1; n /= 2) {
      const std::vector<glm::vec3>& fine = c.levels_.back();
      std::vector<glm::vec3> coarse(size_t(n) * size_t(n));
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          glm::dvec3 sum(0.0);
          for (int dj = 0; dj < 2; ++dj) {
            for (int di = 0; di < 2; ++di) {
              sum += glm::dvec3(fine[size_t(2 * j + dj) * size_t(2 * n) + size_t(2 * i + di)]);
            }
          }
          coarse[size_t(j) * size_t(n) + size_t(i)] = glm::vec3(sum * 0.25);
        }
      }
      c.levels_.push_back(std::move(coarse));
    }
    return c;
  }

  // A chain as the format stores it: RGB float16, level-major, `mip_count` levels.
  static OctahedralMipChain from_half(int base_size, int mip_count,
                                      std::span<const uint16_t> texels) {
    check_size(base_size);
    OctahedralMipChain c;
    c.base_size_ = base_size;
    size_t at = 0;
    for (int m = 0; m < mip_count; ++m) {
      const int n = std::max(base_size >> m, 1);
      const size_t count = size_t(n) * size_t(n);
      if (at + 3 * count > texels.size()) {
        throw std::invalid_argument("OctahedralMipChain: " + std::to_string(texels.size()) +
                                    " halves end inside level " + std::to_string(m));
      }
      std::vector<glm::vec3> level(count);
      for (size_t k = 0; k < count; ++k, at += 3) {
        level[k] = {glm::unpackHalf1x16(texels[at]), glm::unpackHalf1x16(texels[at + 1]),
                    glm::unpackHalf1x16(texels[at + 2])};
      }
      c.levels_.push_back(std::move(level));
    }
    if (at != texels.size()) {
      throw std::invalid_argument("OctahedralMipChain: " + std::to_string(texels.size() - at) +
                                  " halves left after " + std::to_string(mip_count) + " levels");
    }
    return c;
  }

  int base_size() const { return base_size_; }
  int levels() const { return static_cast<int>(levels_.size()); }
  int size(int level) const { return std::max(base_size_ >> level, 1); }
  const std::vector<glm::vec3>& level(int m) const { return levels_[size_t(m)]; }

  glm::vec3 texel(int level, int i, int j) const {
    const int n = size(level);
    const glm::ivec2 p = conventions::octahedral_wrap({i, j}, n);
    return levels_[size_t(level)][size_t(p.y) * size_t(n) + size_t(p.x)];
  }

  glm::vec3 bilinear(int level, glm::vec2 uv) const {
    const int n = size(level);
    const glm::vec2 x(std::clamp(uv.x, 0.0f, 1.0f) * float(n) - 0.5f,
                      std::clamp(uv.y, 0.0f, 1.0f) * float(n) - 0.5f);
    const glm::vec2 f(std::floor(x.x), std::floor(x.y));
    const glm::vec2 w = x - f;
    const int i = static_cast<int>(f.x), j = static_cast<int>(f.y);
    glm::vec3 t00, t10, t01, t11;
    if (i >= 0 && j >= 0 && i + 1 < n && j + 1 < n) {
      // Inside the square no seam rule applies: the four texels are two rows' neighbours.
      const glm::vec3* at = levels_[size_t(level)].data() + size_t(j) * size_t(n) + size_t(i);
      t00 = at[0];
      t10 = at[1];
      t01 = at[n];
      t11 = at[n + 1];
    } else {
      t00 = texel(level, i, j);
      t10 = texel(level, i + 1, j);
      t01 = texel(level, i, j + 1);
      t11 = texel(level, i + 1, j + 1);
    }
    const glm::vec3 row0 = t00 * (1.0f - w.x) + t10 * w.x;
    const glm::vec3 row1 = t01 * (1.0f - w.x) + t11 * w.x;
    return row0 * (1.0f - w.y) + row1 * w.y;
  }

  glm::vec3 trilinear(glm::vec2 uv, float lod) const {
    const float l = std::clamp(lod, 0.0f, float(levels() - 1));
    const int m0 = static_cast<int>(std::floor(l));
    const float t = l - float(m0);
    const glm::vec3 c0 = bilinear(m0, uv);
    if (t == 0.0f || m0 + 1 >= levels()) return c0;
    const glm::vec3 c1 = bilinear(m0 + 1, uv);
    return c0 * (1.0f - t) + c1 * t;
  }

  float lod(float solid_angle) const {
    const float n = float(base_size_);
    return 0.5f * std::log2(solid_angle * (n * n) / 12.5663706143591729539f);
  }

  glm::vec3 mean(const glm::vec3& dir, float solid_angle) const {
    return trilinear(conventions::octahedral_uv(dir), lod(solid_angle));
  }

 private:
  static void check_size(int n) {
    if (n < 1 || (n & (n - 1)) != 0) {
      throw std::invalid_argument("OctahedralMipChain: base size " + std::to_string(n) +
                                  " is not a power of two");
    }
  }

  int base_size_ = 0;
  std::vector<std::vector<glm::vec3>> levels_;
};

}  // namespace trillium::lighting
