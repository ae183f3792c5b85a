// The packed weight textures (runtime/scene/weight_texture.h): the atlas keeps one level, the
// material coordinates a mip chain whose every level is the exact box mean of the archive's
// texels, and level 0 keeps the archive's halves bit for bit.
#include "runtime/scene/weight_texture.h"

#include <gtest/gtest.h>

#include <glm/gtc/packing.hpp>

namespace trillium::runtime {
namespace {

// w x h texels of `lobes` lobes, channel c of lobe k at (x, y) = k + x + 10 y + 100 c (exact in
// float16 for these sizes), alpha 1.
format::WeightTexture ramp(uint32_t w, uint32_t h, uint32_t lobes,
                           format::WeightCoordinates coordinates) {
  format::WeightTexture t;
  t.width = w;
  t.height = h;
  t.lobe_count = lobes;
  t.coordinates = coordinates;
  for (uint32_t k = 0; k < lobes; ++k) {
    for (uint32_t y = 0; y < h; ++y) {
      for (uint32_t x = 0; x < w; ++x) {
        for (int c = 0; c < 3; ++c)
          t.texels.push_back(glm::packHalf1x16(float(k + x + 10 * y + 100 * c)));
        t.texels.push_back(glm::packHalf1x16(1.0f));
      }
    }
  }
  return t;
}

glm::vec4 texel(const std::vector<uint32_t>& words, size_t at) {
  return {glm::unpackHalf1x16(uint16_t(words[at] & 0xffffu)),
          glm::unpackHalf1x16(uint16_t(words[at] >> 16)),
          glm::unpackHalf1x16(uint16_t(words[at + 1] & 0xffffu)),
          glm::unpackHalf1x16(uint16_t(words[at + 1] >> 16))};
}

TEST(WeightTexture, AtlasTextureIsOneLevelOfTheArchiveHalves) {
  const format::WeightTexture t = ramp(4, 3, 2, format::WeightCoordinates::kAtlas);
  std::vector<uint32_t> words = {7u};  // what was there before stays
  const PackedWeightTexture rec = append_weight_texture(t, 1u, words);
  EXPECT_EQ(gpu::pack_record(rec.texture), glm::uvec4(4, 3, 2, 1));
  // Over the atlas, one level of 4 x 3 texels x 2 lobes x 2 words.
  EXPECT_EQ(gpu::pack_record(rec.levels), glm::uvec4(0, 1, 48, 0));
  EXPECT_EQ(weight_texture_levels(t), 1u);
  EXPECT_EQ(weight_texture_words(t), 48u);
  ASSERT_EQ(words.size(), 49u);
  EXPECT_EQ(words[0], 7u);
  for (size_t i = 0; i < 24; ++i) {
    EXPECT_EQ(words[1 + 2 * i], uint32_t(t.texels[4 * i]) | uint32_t(t.texels[4 * i + 1]) << 16);
    EXPECT_EQ(words[2 + 2 * i], uint32_t(t.texels[4 * i + 2]) | uint32_t(t.texels[4 * i + 3])
                                                                    << 16);
  }
}

TEST(WeightTexture, MaterialTextureHasBoxMeanMipsDownToOneTexel) {
  // 5 x 3: levels 5 x 3, 2 x 1 (columns 0-1 and 2-4, all rows), 1 x 1.
  const format::WeightTexture t = ramp(5, 3, 2, format::WeightCoordinates::kMaterial);
  std::vector<uint32_t> words;
  const PackedWeightTexture rec = append_weight_texture(t, 0u, words);
  EXPECT_EQ(weight_texture_levels(t), 3u);
  const uint64_t expected = 2 * 2 * (15 + 2 + 1);
  EXPECT_EQ(weight_texture_words(t), expected);
  EXPECT_EQ(rec.levels.material_coordinates, 1u);
  EXPECT_EQ(rec.levels.levels, 3u);
  EXPECT_EQ(rec.levels.words, expected);
  ASSERT_EQ(words.size(), expected);
  // Level 0 bit for bit.
  for (size_t i = 0; i < 30; ++i)
    EXPECT_EQ(words[2 * i], uint32_t(t.texels[4 * i]) | uint32_t(t.texels[4 * i + 1]) << 16);
  // Level 1, lobe k: x in {0, 1} -> mean x 0.5, x in {2, 3, 4} -> 3; mean y 1.
  const size_t level1 = 2 * 30, level2 = level1 + 2 * 2 * 2;
  for (uint32_t k = 0; k < 2; ++k) {
    const glm::vec4 a = texel(words, level1 + 2 * (2 * k + 0));
    const glm::vec4 b = texel(words, level1 + 2 * (2 * k + 1));
    EXPECT_FLOAT_EQ(a.x, float(k) + 0.5f + 10.0f);
    EXPECT_FLOAT_EQ(b.x, float(k) + 3.0f + 10.0f);
    EXPECT_FLOAT_EQ(b.z, float(k) + 3.0f + 10.0f + 200.0f);
    EXPECT_FLOAT_EQ(a.w, 1.0f);
    // Level 2: the mean of all 15 texels (x 2, y 1), not the mean of level 1's two cells.
    const glm::vec4 c = texel(words, level2 + 2 * k);
    EXPECT_FLOAT_EQ(c.x, float(k) + 2.0f + 10.0f);
    EXPECT_FLOAT_EQ(c.y, float(k) + 2.0f + 10.0f + 100.0f);
  }
}

TEST(WeightTexture, WrongTexelCountIsRefused) {
  format::WeightTexture t = ramp(2, 2, 1, format::WeightCoordinates::kMaterial);
  t.texels.pop_back();
  std::vector<uint32_t> words;
  EXPECT_THROW(append_weight_texture(t, 0u, words), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::runtime
