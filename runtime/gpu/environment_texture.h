// The prefiltered environment (format PrefilteredEnvironment: an equal-area octahedral RGB
// float16 mip chain, level-major, rows in order of increasing v) as the texture that
// shaders/octahedral_map.glsl samples: GL_RGB16F with exactly mip_count levels, texel (i, j) of
// level m at texelFetch(ivec2(i, j), m), nearest sampling state (filtering is done in the
// shader). The halves are uploaded bit for bit, so the CPU mirror
// (lighting::OctahedralMipChain::from_half) sees the same values.
#pragma once

#include <cstdint>
#include <span>

#include "runtime/gl/resources.h"

namespace trillium::gpu {

// Throws std::invalid_argument when base_size is not a power of two, mip_count is outside
// [1, log2(base_size) + 1] or the texel count does not match.
gl::Texture2D upload_octahedral_environment(int base_size, int mip_count,
                                            std::span<const uint16_t> rgb_half);

}  // namespace trillium::gpu
