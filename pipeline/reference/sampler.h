// The uniform numbers one camera sample consumes, and the two generators that make them.
//
// A camera sample draws five 2-D pairs (ShadeSample): the point in the pixel's square, the
// light sample's direction, the light's part and in-texel offset, the BRDF sample's direction
// and the BRDF lobe. Two generators:
//
//   kOwenSobol    (default) each pair is the first two dimensions of the Sobol sequence, a
//                 (0, 2)-sequence in base 2, with the sample index shuffled and each
//                 coordinate scrambled by hash-based nested uniform (Owen) scrambling (Burley
//                 2020, "Practical Hash-based Owen Scrambling"). Every pair of every pixel gets
//                 its own shuffle and scrambles ("padding", as pbrt-v4's PaddedSobolSampler),
//                 so pairs are independent of each other while each pair is stratified in 2-D
//                 over the pixel's samples: any power-of-two prefix of them is a (0, 2)-net.
//                 Each point is uniform on the unit square, so the estimate stays unbiased;
//                 its variance falls faster than 1/spp where the integrand is piecewise smooth
//                 (visibility edges, the map's texels, the BRDF lobe).
//   kIndependent  every number from the pixel's PCG32 stream (plain Monte Carlo, variance
//                 exactly 1/spp), except the point in the pixel, which is jittered in stratum
//                 (k / cols, k % cols) of a rows x cols grid when the sample count is known
//                 (stratification()); the renderer's sampler before kOwenSobol, kept to
//                 measure the trade and to test unbiasedness with independent samples.
//
// Both are pure functions of (seed, pixel, sample index), so an image is the same bytes for any
// thread count, and a render can be continued from any sample index.
#pragma once

#include <cstdint>

#include <glm/vec2.hpp>

#include "pipeline/reference/random.h"

namespace trillium::reference {

struct ShadeSample {
  glm::dvec2 pixel{0.5};      // point in the pixel's square
  glm::dvec2 light{0.0};      // light sample: map row and column, or the sun's cone
  glm::dvec2 light_aux{0.0};  // x: which light part; y: cos theta inside the map texel
  glm::dvec2 brdf{0.0};       // BRDF sample direction
  glm::dvec2 lobe{0.0};       // x: which BRDF lobe (y unused: keeps pairs aligned)
};

enum class SamplerKind { kOwenSobol, kIndependent };

// Name for reports and the CLI ("sobol", "independent"), and its inverse (throws
// std::invalid_argument on an unknown name).
const char* sampler_name(SamplerKind kind);
SamplerKind parse_sampler(const char* name);

// The samples of one pixel of one render seed.
class PixelSampler {
 public:
  // spp: how many samples the pixel will take (kIndependent's pixel strata); 0: not known.
  // first: the first index that will be asked for (kIndependent starts a stream of its own
  // there, so a render can be continued with new independent samples).
  PixelSampler(SamplerKind kind, uint64_t seed, uint64_t pixel, int spp = 0, uint32_t first = 0);
  // Sample `index` (0, 1, 2, ...) of the pixel. kIndependent draws from a stream, so it must be
  // asked for its indices in increasing order from the first one asked for.
  ShadeSample sample(uint32_t index);

 private:
  glm::dvec2 sobol_pair(uint32_t index, uint32_t pair) const;

  static constexpr uint32_t kPairs = 5;
  SamplerKind kind_;
  // Per pair: the index shuffle's seed and the two coordinates' scramble seeds.
  uint32_t seeds_[kPairs][3] = {};
  Pcg32 stream_;
  int strata_rows_ = 1, strata_cols_ = 1;
};

// The (rows, cols) stratification of spp samples: rows <= cols the most nearly square factor
// pair.
void stratification(int spp, int* rows, int* cols);

// Building blocks, exposed for their tests.
namespace sobol {
// Dimension 0 (the van der Corput sequence) and dimension 1 of the Sobol sequence, as 32-bit
// fractions of 2^32.
uint32_t dimension0(uint32_t index);
uint32_t dimension1(uint32_t index);
// Nested uniform scrambling of a 32-bit fraction: a random permutation of [0, 2^32) that keeps
// every dyadic interval together, chosen by seed.
uint32_t owen_scramble(uint32_t x, uint32_t seed);
// owen_scramble(dimension0(index), seed), with one bit reversal instead of three.
uint32_t scrambled_dimension0(uint32_t index, uint32_t seed);
}  // namespace sobol

}  // namespace trillium::reference
