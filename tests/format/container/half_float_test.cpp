// binary16 conversions against exhaustive and analytic answers.
#include "format/container/half_float.h"

#include <bit>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace trillium::format {
namespace {

// The exact value of a half, from its fields (independent of half_to_float).
double half_value(uint16_t h) {
  const int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  const double s = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 0) return s * std::ldexp(m, -24);
  if (e == 31) return m ? std::numeric_limits<double>::quiet_NaN() : s * INFINITY;
  return s * std::ldexp(1024 + m, e - 25);
}

TEST(HalfFloat, EveryHalfConvertsExactlyAndBack) {
  for (uint32_t h = 0; h < 65536; ++h) {
    const float f = half_to_float(static_cast<uint16_t>(h));
    const double want = half_value(static_cast<uint16_t>(h));
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(f)) << h;
      EXPECT_FALSE(half_is_finite(static_cast<uint16_t>(h)));
      continue;
    }
    ASSERT_EQ(double{f}, want) << "half " << h;
    ASSERT_EQ(float_to_half(f), h) << "half " << h;
    EXPECT_EQ(half_is_finite(static_cast<uint16_t>(h)), std::isfinite(want));
  }
}

// Round to nearest, ties to even, checked against the two neighbouring halves for many floats.
TEST(HalfFloat, RoundsToNearestEven) {
  uint32_t checked = 0;
  for (uint32_t bits = 0; bits < 0x47800000u; bits += 0x1f3) {  // [0, 65536) in float
    const float f = std::bit_cast<float>(bits);
    const uint16_t h = float_to_half(f);
    const double got = half_value(h);
    const double below = half_value(static_cast<uint16_t>(h - (h > 0 ? 1 : 0)));
    const double above = half_value(static_cast<uint16_t>(h + 1));
    const double err = std::fabs(got - f);
    if (std::isinf(got)) {
      EXPECT_GE(f, 65520.0f);
      continue;
    }
    ASSERT_LE(err, std::fabs(below - f)) << f;
    if (!std::isinf(above)) {
      ASSERT_LE(err, std::fabs(above - f)) << f;
      if (err == std::fabs(above - f) && err > 0) {
        EXPECT_EQ(h & 1, 0) << "tie not to even at " << f;
      }
    }
    EXPECT_EQ(float_to_half(-f), h | 0x8000) << f;
    ++checked;
  }
  EXPECT_GT(checked, 100000u);
  EXPECT_EQ(float_to_half(65504.0f), 0x7bff);
  EXPECT_EQ(float_to_half(65519.99f), 0x7bff);
  EXPECT_EQ(float_to_half(65520.0f), 0x7c00);               // the tie rounds to even: infinity
  EXPECT_EQ(float_to_half(std::ldexp(1.0f, -25)), 0x0000);  // tie between 0 and 2^-24
  EXPECT_EQ(float_to_half(std::ldexp(1.5f, -25)), 0x0001);
  EXPECT_EQ(float_to_half(INFINITY), 0x7c00);
  EXPECT_TRUE(std::isnan(half_to_float(float_to_half(NAN))));
}

}  // namespace
}  // namespace trillium::format
