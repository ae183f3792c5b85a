#include "runtime/scene/weight_texture.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <glm/gtc/packing.hpp>
#include <glm/vec4.hpp>

namespace trillium::runtime {
namespace {

uint32_t level_side(uint32_t side, uint32_t level) {
  return std::max(1u, side >> level);
}

// Level l's float texels: each the mean of the level-0 texels in its cell of the partition of
// level 0 into max(1, w >> l) x max(1, h >> l) cells (an odd side's last cell takes the extra
// texel), so every level is the exact box mean of the archive's texels.
std::vector<glm::vec4> level_means(const std::vector<glm::vec4>& base, uint32_t w, uint32_t h,
                                   uint32_t lobes, uint32_t level) {
  const uint32_t lw = level_side(w, level), lh = level_side(h, level);
  std::vector<glm::vec4> out(size_t(lw) * lh * lobes);
  for (uint32_t k = 0; k < lobes; ++k) {
    for (uint32_t y = 0; y < lh; ++y) {
      const uint32_t y0 = y * h / lh, y1 = (y + 1) * h / lh;
      for (uint32_t x = 0; x < lw; ++x) {
        const uint32_t x0 = x * w / lw, x1 = (x + 1) * w / lw;
        glm::dvec4 sum(0.0);
        for (uint32_t sy = y0; sy < y1; ++sy) {
          for (uint32_t sx = x0; sx < x1; ++sx)
            sum += glm::dvec4(base[(size_t(k) * h + sy) * w + sx]);
        }
        out[(size_t(k) * lh + y) * lw + x] = glm::vec4(sum / double((y1 - y0) * (x1 - x0)));
      }
    }
  }
  return out;
}

void pack(const std::vector<glm::vec4>& texels, std::vector<uint32_t>& words) {
  for (const glm::vec4& t : texels) {
    words.push_back(uint32_t(glm::packHalf1x16(t.x)) | (uint32_t(glm::packHalf1x16(t.y)) << 16));
    words.push_back(uint32_t(glm::packHalf1x16(t.z)) | (uint32_t(glm::packHalf1x16(t.w)) << 16));
  }
}

}  // namespace

uint32_t weight_texture_levels(const format::WeightTexture& w) {
  if (w.coordinates == format::WeightCoordinates::kAtlas) return 1;
  uint32_t levels = 1;
  while (level_side(w.width, levels - 1) > 1 || level_side(w.height, levels - 1) > 1) ++levels;
  return levels;
}

uint64_t weight_texture_words(const format::WeightTexture& w) {
  uint64_t words = 0;
  for (uint32_t l = 0; l < weight_texture_levels(w); ++l)
    words += 2 * uint64_t(level_side(w.width, l)) * level_side(w.height, l) * w.lobe_count;
  return words;
}

PackedWeightTexture append_weight_texture(const format::WeightTexture& w, uint32_t word_base,
                                          std::vector<uint32_t>& words) {
  const size_t texels = size_t(w.width) * w.height;
  if (w.width == 0 || w.height == 0 || w.texels.size() != texels * w.lobe_count * 4) {
    throw std::invalid_argument(std::to_string(w.texels.size()) + " halves for " +
                                std::to_string(w.width) + " x " + std::to_string(w.height) + " x " +
                                std::to_string(w.lobe_count) + " lobes");
  }
  const uint32_t levels = weight_texture_levels(w);
  // Level 0 keeps the archive's halves bit for bit.
  for (size_t i = 0; i < texels * w.lobe_count; ++i) {
    words.push_back(uint32_t(w.texels[4 * i]) | (uint32_t(w.texels[4 * i + 1]) << 16));
    words.push_back(uint32_t(w.texels[4 * i + 2]) | (uint32_t(w.texels[4 * i + 3]) << 16));
  }
  if (levels > 1) {
    std::vector<glm::vec4> base(texels * w.lobe_count);
    for (size_t i = 0; i < base.size(); ++i) {
      for (int c = 0; c < 4; ++c) base[i][c] = glm::unpackHalf1x16(w.texels[4 * i + size_t(c)]);
    }
    for (uint32_t l = 1; l < levels; ++l)
      pack(level_means(base, w.width, w.height, w.lobe_count, l), words);
  }
  PackedWeightTexture p;
  p.texture.width = w.width;
  p.texture.height = w.height;
  p.texture.lobe_count = w.lobe_count;
  p.texture.texels = word_base;
  p.levels.material_coordinates = uint32_t(w.coordinates == format::WeightCoordinates::kMaterial);
  p.levels.levels = levels;
  p.levels.words = uint32_t(weight_texture_words(w));
  return p;
}

}  // namespace trillium::runtime
