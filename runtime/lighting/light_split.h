// The per-pixel lookup's lighting, split so that every node the traversal visits sees an exact
// integral of the environment (docs/all-frequency-lighting.md says why and what it costs):
//
//   L = R + sum_s P_s delta(omega - d_s)
//
//   R    the remainder: the map with every texel clamped at a cap c (min(L, c) per channel),
//        an equal-area octahedral float16 chain like the archive's; bounded, so a filtered
//        lookup over a triangle is close to its mean, and the shader makes the lookups of a
//        node's four children add up to the node's integral exactly (mass-conserving), and the
//        20 roots to `remainder_total`.
//   P_s  compact sources: what lies above the cap, gathered into at most `max_sources` points,
//        each carrying the exact excess power (radiance x solid angle) of what it stands for:
//        k x k equal-area points per base texel when the budget allows (k <= 4), else one point
//        per texel of the finest mip level where they fit, at its excess-weighted centroid. A point
//        lies in exactly one leaf of the basis at any rotation, so its power is counted once at
//        every level, however small the source.
//
// The decomposition is exact texel by texel (R + excess = L in float, R stored as float16
// exactly because c is a float16 value), so sum_s P_s + remainder_total is the integral of the
// stored map. Units are the archive's stored units (radiance / prefiltered scale).
//
// GPU layout (shaders/render/render_sources.glsl): vec4[0] = (remainder_total.rgb, count), then
// per source (direction.xyz, spread), (power.rgb, 0).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "runtime/lighting/octahedral_sampler.h"

namespace trillium::lighting {

// The most source points a pixel evaluates (shaders/render/render_sources.glsl has the same).
inline constexpr int kMaxLightSources = 32;

struct LightSplitOptions {
  int max_sources = kMaxLightSources;  // 0 keeps everything in the remainder
  // The cap is `cap_over_mean` times the map's mean radiance (largest channel): texels brighter
  // than that are compact by construction (they cover less than 1 / cap_over_mean of the sphere).
  double cap_over_mean = 8.0;
  // Sources are gathered at the finest mip level (up to this one) where they fit in max_sources
  // points; what still does not fit stays in the remainder.
  int coarsest_source_level = 3;
};

struct LightSource {
  glm::vec3 direction{0.0f, 1.0f, 0.0f};  // unit, map frame
  glm::vec3 power{0.0f};                  // integral of the excess radiance it stands for (sr)
  // How far the excess it stands for spreads about `direction`, as (r / 2)^2 of a disk of that
  // extent (radius r, radians): the square of the GGX width a lobe must widen by to see the
  // source's extent rather than a point (runtime/cpu/glossy.h).
  float spread = 0.0f;
};

struct SplitEnvironment {
  std::vector<uint16_t> remainder_halves;  // RGB float16, level-major, the archive's mip count
  OctahedralMipChain remainder;            // the same values in float
  glm::vec3 remainder_total{0.0f};         // integral of R over the sphere (from the base level)
  // R above the horizon, mirrored below it (mirror_below_horizon): what a lobe clipped at the
  // horizon's plane reads, so that a filter reaching below the plane sees the light just above it
  // rather than the map's ground. Same layout as remainder_halves.
  std::vector<uint16_t> remainder_above_halves;
  OctahedralMipChain remainder_above;
  std::vector<LightSource> sources;
  float cap = 0.0f;              // the float16 cap c (infinity: no cap)
  int source_level = 0;          // mip level the sources were gathered at
  int source_subdivision = 1;    // k: at level 0 each source texel is k x k points
  glm::dvec3 source_total{0.0};  // sum of the sources' power (double)

  // The GPU array (layout above).
  std::vector<glm::vec4> packed() const;
};

// Splits a stored chain (OctahedralMipChain::from_half of the archive's texels).
SplitEnvironment split_environment(const OctahedralMipChain& chain,
                                   const LightSplitOptions& options = {});

// Base texels (N x N, the map's layout) with every texel whose centre lies below the horizon
// (y < 0) replaced by its mirror image across it: the texel holding (x, -y, z). The equal-area
// map folds its outer triangles onto the inner diamond across the diamond's edges, so the mirror
// of a texel is a texel, found in integers; texels whose centre is on the horizon keep their value.
std::vector<glm::vec3> mirror_below_horizon(std::span<const glm::vec3> base_texels, int base);

// Integral of a chain's base level over the sphere (each texel 4 pi / N^2 sr), in double.
glm::dvec3 base_integral(const OctahedralMipChain& chain);

}  // namespace trillium::lighting
