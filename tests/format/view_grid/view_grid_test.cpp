#include "format/conventions/view_grid.h"

#include <random>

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

}  // namespace
}  // namespace trillium::conventions
