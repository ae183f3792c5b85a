#include "pipeline/reference/sampler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trillium::reference {
namespace sobol {
namespace {

uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// A bijection in which each bit is flipped by a function of the bits below it only (adding the
// seed carries upwards; x * c with c even depends only on the bits below each one), so on
// bit-reversed values each bit is flipped by a function of the bits above it: nested uniform
// scrambling. The constants are Burley's (2020).
uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

// Sobol's second dimension is a linear map over GF(2): x = C index, with column k of C the k-th
// row of Pascal's triangle mod 2 (v <- v ^ (v >> 1) from the top bit). Applied a byte of the
// index at a time from four tables of the columns' combinations, since shuffled indices use all
// 32 bits.
struct Dimension1Tables {
  uint32_t byte[4][256];
};

constexpr Dimension1Tables make_dimension1_tables() {
  uint32_t column[32] = {};
  uint32_t v = 0x80000000u;
  for (int k = 0; k < 32; ++k, v ^= v >> 1) column[k] = v;
  Dimension1Tables t{};
  for (int b = 0; b < 4; ++b)
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t x = 0;
      for (int k = 0; k < 8; ++k)
        if (i & (1u << k)) x ^= column[8 * b + k];
      t.byte[b][i] = x;
    }
  return t;
}

constexpr Dimension1Tables kDimension1 = make_dimension1_tables();

}  // namespace

uint32_t dimension0(uint32_t index) {
  return reverse_bits(index);
}

uint32_t dimension1(uint32_t index) {
  return kDimension1.byte[0][index & 0xffu] ^ kDimension1.byte[1][(index >> 8) & 0xffu] ^
         kDimension1.byte[2][(index >> 16) & 0xffu] ^ kDimension1.byte[3][index >> 24];
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

uint32_t scrambled_dimension0(uint32_t index, uint32_t seed) {
  return reverse_bits(laine_karras_permutation(index, seed));
}

}  // namespace sobol

namespace {

constexpr double kInv2Pow32 = 1.0 / 4294967296.0;

uint32_t derive(uint64_t key, uint32_t salt) {
  return uint32_t(mix64(key ^ (uint64_t(salt) * 0x9e3779b97f4a7c15ull)) >> 32);
}

}  // namespace

const char* sampler_name(SamplerKind kind) {
  return kind == SamplerKind::kOwenSobol ? "sobol" : "independent";
}

SamplerKind parse_sampler(const char* name) {
  const std::string n = name;
  if (n == "sobol") return SamplerKind::kOwenSobol;
  if (n == "independent") return SamplerKind::kIndependent;
  throw std::invalid_argument("unknown sampler '" + n + "' (expected sobol or independent)");
}

void stratification(int spp, int* rows, int* cols) {
  int r = int(std::sqrt(double(spp)));
  while (r > 1 && spp % r != 0) --r;
  *rows = std::max(1, r);
  *cols = std::max(1, spp / *rows);
}

PixelSampler::PixelSampler(SamplerKind kind, uint64_t seed, uint64_t pixel, int spp, uint32_t first)
    : kind_(kind), stream_(mix64(seed) + uint64_t(first) * 0x9e3779b97f4a7c15ull, pixel) {
  if (spp > 0) stratification(spp, &strata_rows_, &strata_cols_);
  const uint64_t key = mix64(mix64(seed) ^ pixel);
  for (uint32_t p = 0; p < kPairs; ++p)
    for (uint32_t k = 0; k < 3; ++k) seeds_[p][k] = derive(key, 3 * p + k);
}

glm::dvec2 PixelSampler::sobol_pair(uint32_t index, uint32_t pair) const {
  // The shuffle is an Owen scramble of the index's bits: it permutes the samples inside every
  // aligned power-of-two block, so prefixes stay nets.
  const uint32_t* seed = seeds_[pair];
  const uint32_t shuffled = sobol::owen_scramble(index, seed[0]);
  // owen_scramble(dimension0(i)) = reverse(permutation(i)): the two bit reversals cancel.
  const uint32_t x = sobol::scrambled_dimension0(shuffled, seed[1]);
  const uint32_t y = sobol::owen_scramble(sobol::dimension1(shuffled), seed[2]);
  return {double(x) * kInv2Pow32, double(y) * kInv2Pow32};
}

ShadeSample PixelSampler::sample(uint32_t index) {
  ShadeSample s;
  glm::dvec2* pairs[kPairs] = {&s.pixel, &s.light, &s.light_aux, &s.brdf, &s.lobe};
  for (uint32_t p = 0; p < kPairs; ++p)
    *pairs[p] = kind_ == SamplerKind::kOwenSobol ? sobol_pair(index, p) : stream_.next_2d();
  if (kind_ == SamplerKind::kIndependent) {
    const uint32_t stratum = index % uint32_t(strata_rows_ * strata_cols_);
    s.pixel.x = (double(stratum % uint32_t(strata_cols_)) + s.pixel.x) / strata_cols_;
    s.pixel.y = (double(stratum / uint32_t(strata_cols_)) + s.pixel.y) / strata_rows_;
  }
  return s;
}

}  // namespace trillium::reference
