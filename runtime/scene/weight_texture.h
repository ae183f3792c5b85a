// A material's weight texture as the renderers read it (shaders/render/render_layout.h, weight
// texture records): the archive's float16 texels packed in pairs, two words per texel and lobe.
//
//   atlas coordinates     one level, read at the atlas texcoord like the visibility texture
//   material coordinates  the texture and its mip chain, level-major (level l is max(1, w >> l)
//                         by max(1, h >> l), each texel the mean of the level-0 texels in its
//                         cell of a partition of level 0),
//                         read at the material's texcoords with wrapping, trilinearly at the
//                         level the sample's footprint covers (B is linear in the weights, so a
//                         box-filtered level is the footprint's exact mean weight)
//
// Each level is lobe-major, rows from the top, 2 words per texel: (r | g << 16, b | a << 16).
#pragma once

#include <cstdint>
#include <vector>

#include "format/container/archive.h"
#include "shaders/render/render_layout.h"

namespace trillium::runtime {

// Levels the renderers read: 1 over the atlas, the full chain down to 1 x 1 otherwise.
uint32_t weight_texture_levels(const format::WeightTexture& w);

// Words the packed texture takes, every level included.
uint64_t weight_texture_words(const format::WeightTexture& w);

// A packed texture's two records (render_layout.h: weight texture t at records 2 t, 2 t + 1).
struct PackedWeightTexture {
  gpu::WeightTextureRecord texture;
  gpu::WeightLevelsRecord levels;
};

// Appends the packed texture to `words` (from word_base = words.size() on) and returns its
// records. Throws std::invalid_argument when the texel count does not match the sizes.
PackedWeightTexture append_weight_texture(const format::WeightTexture& w, uint32_t word_base,
                                          std::vector<uint32_t>& words);

}  // namespace trillium::runtime
