// Deterministic random numbers for the reference renderer: PCG32 (O'Neill 2014, the
// XSH-RR output of a 64-bit LCG) and SplitMix64 for deriving independent per-pixel streams
// from (seed, pixel). Each pixel owns its generator, so the image does not depend on the
// thread count or the order pixels are rendered in.
#pragma once

#include <cstdint>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace trillium::reference {

// SplitMix64 finaliser: a bijective mix of 64 bits (Steele, Lea, Flood 2014).
inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class Pcg32 {
 public:
  // A stream per (seed, stream id): the id selects the LCG increment, the seed its state.
  Pcg32(uint64_t seed, uint64_t stream) : state_(0), inc_((mix64(stream) << 1) | 1u) {
    next_u32();
    state_ += mix64(seed ^ 0x5851f42d4c957f2dull);
    next_u32();
  }

  uint32_t next_u32() {
    const uint64_t old = state_;
    state_ = old * 6364136223846793005ull + inc_;
    const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
    const uint32_t rot = uint32_t(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }

  // Uniform in [0, 1) with 53 random bits.
  double next_double() {
    const uint64_t hi = next_u32(), lo = next_u32();
    return double(((hi << 32) | lo) >> 11) * 0x1.0p-53;
  }
  glm::dvec2 next_2d() {
    const double a = next_double();
    return {a, next_double()};
  }

 private:
  uint64_t state_;
  uint64_t inc_;
};

// The generator of pixel (x, y) of an image `width` wide, for a render seed.
inline Pcg32 pixel_rng(uint64_t seed, int x, int y, int width) {
  const uint64_t pixel = uint64_t(y) * uint64_t(width) + uint64_t(x);
  return Pcg32(mix64(seed), pixel);
}

}  // namespace trillium::reference
