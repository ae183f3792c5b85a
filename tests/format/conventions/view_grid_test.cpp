#include "format/conventions/view_grid.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace trillium::conventions {
namespace {

TEST(ViewGrid, HemiOctahedralMapRoundTrips) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int i = 0; i < 10000; ++i) {
    const double u = u01(rng), v = u01(rng);
    const glm::dvec3 w = hemi_oct_direction(u, v);
    EXPECT_NEAR(glm::length(w), 1.0, 1e-12);
    EXPECT_GE(w.z, 0.0);
    const glm::dvec2 back = hemi_oct_coords(w);
    EXPECT_NEAR(back.x, u, 1e-12);
    EXPECT_NEAR(back.y, v, 1e-12);
  }
  EXPECT_NEAR(hemi_oct_direction(0.5, 0.5).z, 1.0, 1e-15);  // centre = normal
  EXPECT_NEAR(hemi_oct_direction(0.0, 0.3).z, 0.0, 1e-15);  // edge = horizon
}

TEST(ViewGrid, SliceWeightsAreBilinearAndExactAtNodes) {
  const uint32_t n = 8;
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const glm::dvec3 w = hemi_oct_direction(double(i) / (n - 1), double(j) / (n - 1));
      const SliceWeights s = slice_weights(w, n);
      double best = 0;
      uint32_t at = 0;
      for (int k = 0; k < 4; ++k) {
        if (s.weight[k] > best) best = s.weight[k], at = s.slice[k];
      }
      EXPECT_NEAR(best, 1.0, 1e-9);
      EXPECT_EQ(at, j * n + i);
    }
  }
  // Below the horizon: lifted, still valid weights.
  const SliceWeights s = slice_weights({0.3, 0.2, -0.5}, n);
  EXPECT_NEAR(s.weight[0] + s.weight[1] + s.weight[2] + s.weight[3], 1.0, 1e-12);
}

TEST(ViewGrid, HorizonSlicesAreTiltedTo89Point9Degrees) {
  const glm::dvec3 w = slice_view(0, 3, 8);
  EXPECT_NEAR(std::acos(w.z) * 180 / 3.14159265358979323846, kMaxViewAngleDeg, 1e-9);
  EXPECT_NEAR(glm::length(w), 1.0, 1e-12);
}

TEST(ViewGrid, AlbedoSamplesAreEveryDegreeStepToTheTiltedHorizon) {
  EXPECT_EQ(albedo_sample_angle_deg(0, 91), 0.0);
  EXPECT_NEAR(albedo_sample_angle_deg(45, 91), 45.0, 1e-12);
  EXPECT_EQ(albedo_sample_angle_deg(90, 91), kMaxViewAngleDeg);
  EXPECT_NEAR(albedo_sample_angle_deg(1, 3), 45.0, 1e-12);
}

TEST(ViewGrid, AlbedoIsLinearInThetaBetweenSamples) {
  const float a[3] = {0.2f, 0.4f, 1.0f};  // at 0, 45 and 90 degrees
  auto at_deg = [&](double deg) {
    const double t = deg * 3.14159265358979323846 / 180;
    return albedo_at(a, 3, {std::sin(t), 0.0, std::cos(t)});
  };
  EXPECT_EQ(at_deg(0), a[0]);
  EXPECT_NEAR(at_deg(45), a[1], 1e-7);
  EXPECT_NEAR(at_deg(22.5), 0.3, 1e-7);
  EXPECT_NEAR(at_deg(67.5), 0.7, 1e-7);
  EXPECT_EQ(at_deg(90), a[2]);
  // Below the horizon counts as the horizon; the length of the view does not matter.
  EXPECT_EQ(albedo_at(a, 3, {0.5, 0.0, -0.5}), a[2]);
  EXPECT_EQ(albedo_at(a, 3, {0.0, 0.0, 7.0}), a[0]);
}

TEST(ViewGrid, EnergyCorrectionGivesTheBlendTheAlbedo) {
  const uint32_t n = 4;
  std::vector<float> energy(n * n);
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) energy[j * n + i] = 0.1f + 0.05f * float(i) + 0.2f * float(j);
  }
  const float albedo[2] = {0.3f, 0.9f};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int k = 0; k < 1000; ++k) {
    const glm::dvec3 v = hemi_oct_direction(u01(rng), u01(rng));
    const SliceWeights s = slice_weights(v, n);
    const double c = energy_correction(albedo, 2, energy.data(), s, v);
    double blended = 0;
    for (int q = 0; q < 4; ++q) blended += c * s.weight[q] * energy[s.slice[q]];
    EXPECT_NEAR(blended, albedo_at(albedo, 2, v), 1e-6);
  }
  // Nothing to scale: the blend is used as it is.
  const std::vector<float> zero(n * n, 0.0f);
  EXPECT_EQ(energy_correction(albedo, 2, zero.data(), slice_weights({0, 0, 1}, n), {0, 0, 1}), 1.0);
}

}  // namespace
}  // namespace trillium::conventions
