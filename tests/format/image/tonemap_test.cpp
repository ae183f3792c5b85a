// Tone mappers and the sRGB transfer against their published closed forms, and the GLSL copy
// (shaders/tonemap.glsl, compiled here as C++ against glm) against the C++ one.
#include "format/image/tonemap.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <glm/common.hpp>
#include <glm/exponential.hpp>

namespace trillium::image {
namespace glsl {
// GLSL's built-ins, from glm; the shader file is written in the common subset of both languages.
using glm::clamp;
using glm::exp2;
using glm::max;
using glm::min;
using glm::pow;
using glm::vec3;
#include "shaders/tonemap.glsl"
}  // namespace glsl
namespace {

// Khronos PBR Neutral in double, written from the specification's case formulas.
glm::dvec3 pbr_neutral_reference(glm::dvec3 c) {
  const double f90 = 0.04, ks = 0.8 - f90, kd = 0.15;
  const double x = std::min({c.x, c.y, c.z});
  const double f = x <= 2 * f90 ? x - x * x / (4 * f90) : f90;
  const double p = std::max({c.x - f, c.y - f, c.z - f});
  if (p <= ks) return c - f;
  const double pn = 1 - (1 - ks) * (1 - ks) / (p + 1 - 2 * ks);
  const double g = 1 / (kd * (p - pn) + 1);
  return (c - f) * (pn / p) * g + glm::dvec3(pn) * (1 - g);
}

double aces_reference(double x) {
  return std::clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

TEST(SrgbTransfer, KnownValuesAndInverse) {
  EXPECT_EQ(linear_to_srgb(0.0f), 0.0f);
  EXPECT_NEAR(linear_to_srgb(1.0f), 1.0f, 1e-6);
  // The two branches meet at the published break point (0.0031308 -> 0.04045).
  EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-6);
  EXPECT_NEAR(linear_to_srgb(0.5f), 1.055 * std::pow(0.5, 1 / 2.4) - 0.055, 1e-6);
  EXPECT_NEAR(linear_to_srgb(0.001f), 0.01292f, 1e-7);
  EXPECT_EQ(linear_to_srgb(-1.0f), 0.0f);
  EXPECT_NEAR(linear_to_srgb(7.0f), 1.0f, 1e-6);
  EXPECT_EQ(linear_to_srgb(std::numeric_limits<float>::quiet_NaN()), 0.0f);
  for (int i = 0; i <= 1000; ++i) {
    const float v = i / 1000.0f;
    EXPECT_NEAR(srgb_to_linear(linear_to_srgb(v)), v, 2e-6) << v;
  }
}

TEST(ToneMap, LinearClamps) {
  const glm::vec3 out = tone_map({-0.5f, 0.25f, 3.0f}, ToneMapper::kLinear);
  EXPECT_EQ(out, glm::vec3(0.0f, 0.25f, 1.0f));
}

TEST(ToneMap, PbrNeutralKnownValues) {
  // Below the knee the mapper only subtracts the toe offset: min > 0.08 subtracts F90 = 0.04.
  glm::vec3 out = tone_map({0.5f, 0.3f, 0.2f}, ToneMapper::kPbrNeutral);
  EXPECT_NEAR(out.r, 0.46f, 1e-6);
  EXPECT_NEAR(out.g, 0.26f, 1e-6);
  EXPECT_NEAR(out.b, 0.16f, 1e-6);
  // Toe: min 0.05 <= 0.08 subtracts 0.05 - 0.05^2 / 0.16 = 0.034375.
  out = tone_map({0.05f, 0.5f, 0.5f}, ToneMapper::kPbrNeutral);
  EXPECT_NEAR(out.r, 0.05 - 0.034375, 1e-6);
  EXPECT_NEAR(out.g, 0.5 - 0.034375, 1e-6);
  // Grey 1.0: p = 0.96, new peak 1 - 0.24^2 / 0.44, and grey stays grey.
  out = tone_map(glm::vec3(1.0f), ToneMapper::kPbrNeutral);
  const double grey = 1.0 - 0.24 * 0.24 / 0.44;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], grey, 1e-6);
  // Very bright input approaches but never exceeds 1.
  out = tone_map(glm::vec3(1e6f), ToneMapper::kPbrNeutral);
  for (int c = 0; c < 3; ++c) {
    EXPECT_GT(out[c], 0.9999f);
    EXPECT_LE(out[c], 1.0f);
  }
}

TEST(ToneMap, PbrNeutralMatchesSpecificationEverywhere) {
  double worst = 0;
  for (double r = 0; r <= 8; r += 0.37) {
    for (double g = 0; g <= 8; g += 0.41) {
      for (double b : {0.0, 0.01, 0.07, 0.09, 0.5, 0.9, 2.0, 16.0}) {
        const glm::dvec3 ref = pbr_neutral_reference({r, g, b});
        const glm::vec3 out = tone_map(glm::vec3(r, g, b), ToneMapper::kPbrNeutral);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(out[c] - ref[c]));
      }
    }
  }
  EXPECT_LT(worst, 2e-6);
}

TEST(ToneMap, PbrNeutralIsContinuousAndMonotonicOnGrey) {
  float prev = -1;
  for (int i = 0; i <= 20000; ++i) {
    const float v = i * 0.001f;
    const float out = tone_map(glm::vec3(v), ToneMapper::kPbrNeutral).r;
    EXPECT_GE(out, prev) << v;
    if (prev >= 0) {
      EXPECT_LT(out - prev, 0.0015f) << v;  // no jump at the toe or the knee
    }
    prev = out;
  }
}

TEST(ToneMap, AcesKnownValues) {
  EXPECT_EQ(tone_map(glm::vec3(0.0f), ToneMapper::kAces).r, 0.0f);
  EXPECT_NEAR(tone_map(glm::vec3(1.0f), ToneMapper::kAces).r, 2.54 / 3.16, 1e-6);
  EXPECT_EQ(tone_map(glm::vec3(100.0f), ToneMapper::kAces).r, 1.0f);  // 2.51 / 2.43 > 1: clamped
  for (double x = 0; x < 20; x += 0.013) {
    EXPECT_NEAR(tone_map(glm::vec3(float(x)), ToneMapper::kAces).g, aces_reference(float(x)), 2e-6);
  }
}

TEST(ToneMap, NamesRoundTrip) {
  for (ToneMapper t : {ToneMapper::kLinear, ToneMapper::kPbrNeutral, ToneMapper::kAces}) {
    EXPECT_EQ(parse_tone_mapper(tone_mapper_name(t)), t);
  }
  EXPECT_THROW(parse_tone_mapper("filmic"), std::invalid_argument);
}

TEST(ToneMap, GlslMatchesCpp) {
  static_assert(int(ToneMapper::kLinear) == 0 && int(ToneMapper::kPbrNeutral) == 1 &&
                int(ToneMapper::kAces) == 2);
  EXPECT_EQ(glsl::TRILLIUM_TONEMAP_PBR_NEUTRAL, int(ToneMapper::kPbrNeutral));
  EXPECT_EQ(glsl::TRILLIUM_TONEMAP_ACES, int(ToneMapper::kAces));
  double worst = 0;
  for (ToneMapper t : {ToneMapper::kLinear, ToneMapper::kPbrNeutral, ToneMapper::kAces}) {
    for (double stops : {-2.0, 0.0, 1.5}) {
      for (float r = 0; r < 6; r += 0.29f) {
        for (float g : {0.0f, 0.02f, 0.08f, 0.3f, 0.76f, 1.0f, 4.0f}) {
          const glm::vec3 in(r, g, 0.5f * r + 0.1f);
          const glm::vec3 gl = glsl::trillium_display_encode(in, int(t), float(stops));
          Image img(1, 1, 3);
          img.data = {in.r, in.g, in.b};
          const Image cpu = tonemap_to_display(img, t, stops);
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, double(std::fabs(gl[c] - cpu.data[c])));
        }
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(glsl::trillium_srgb_to_linear(0.5f), srgb_to_linear(0.5f), 1e-7);
}

TEST(ToneMap, ExposureIsAPowerOfTwo) {
  Image img(2, 1, 1);
  img.data = {0.1f, 0.2f};
  const Image doubled = tonemap_to_display(img, ToneMapper::kLinear, 1.0);
  EXPECT_EQ(doubled.channels, 3);
  EXPECT_NEAR(doubled.at(0, 0, 0), linear_to_srgb(0.2f), 1e-6);
  EXPECT_NEAR(doubled.at(1, 0, 2), linear_to_srgb(0.4f), 1e-6);
}

}  // namespace
}  // namespace trillium::image
