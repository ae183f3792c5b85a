#include "format/conventions/rotation_grid.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

namespace trillium::conventions {
namespace {

std::vector<RotationGrid> grids() {
  return {RotationGrid::euler(24, 12, 24), RotationGrid::euler(8, 5, 8), RotationGrid::hopf(2, 24),
          RotationGrid::hopf(1, 12)};
}

TEST(RotationGrid, SamplesAreRotationsAndFindThemselves) {
  for (const RotationGrid& g : grids()) {
    for (uint32_t s = 0; s < g.size(); s += 7) {
      const glm::dmat3 r = g.rotation(s);
      EXPECT_NEAR(glm::determinant(r), 1.0, 1e-12);
      const RotationWeights n = g.nearest(r);
      // The nearest sample is s itself (or, at the Euler poles, one with the same rotation).
      EXPECT_LT(rotation_angle_between(g.rotation(n.sample[0]), r), 1e-9) << g.name() << " " << s;
      const RotationWeights w = g.interpolate(r);
      double sum = 0;
      for (int i = 0; i < w.count; ++i) sum += w.weight[i];
      EXPECT_NEAR(sum, 1.0, 1e-12);
    }
  }
}

// The interpolated (weighted) rotation of random rotations is closer than the nearest sample.
TEST(RotationGrid, InterpolationBeatsNearestOnASmoothFunction) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> gauss;
  for (const RotationGrid& g : grids()) {
    // f(R) = the direction R applies to a fixed local vector (smooth on SO(3)).
    const glm::dvec3 probe = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
    double err_nearest = 0, err_interp = 0;
    for (int i = 0; i < 2000; ++i) {
      const glm::dmat3 r = glm::mat3_cast(
          glm::normalize(glm::dquat(gauss(rng), gauss(rng), gauss(rng), gauss(rng))));
      const glm::dvec3 truth = r * probe;
      const RotationWeights n = g.nearest(r), w = g.interpolate(r);
      err_nearest += glm::length(g.rotation(n.sample[0]) * probe - truth);
      glm::dvec3 blend(0.0);
      for (int k = 0; k < w.count; ++k) blend += w.weight[k] * (g.rotation(w.sample[k]) * probe);
      err_interp += glm::length(blend - truth);
    }
    EXPECT_LT(err_interp, 0.6 * err_nearest) << g.name();
  }
}

TEST(RotationGrid, HopfCoversBetterThanEulerAtEqualSize) {
  // About 7,000 samples each: the paper's 24 x 12 x 24 Euler grid and depth 2 x 42 twists.
  const RotationGrid e = RotationGrid::euler(24, 12, 24), h = RotationGrid::hopf(2, 42);
  EXPECT_NEAR(double(h.size()) / e.size(), 1.0, 0.05);
  const double re = e.covering_radius(), rh = h.covering_radius();
  EXPECT_LT(rh, re);
  RecordProperty("euler_covering_deg", std::to_string(re * 180 / std::numbers::pi));
  RecordProperty("hopf_covering_deg", std::to_string(rh * 180 / std::numbers::pi));
}

TEST(RotationGrid, RejectsBadDimensions) {
  EXPECT_THROW(RotationGrid::from_name("euler-zyz", {4, 1, 4}), std::invalid_argument);
  EXPECT_THROW(RotationGrid::from_name("hopf-icosa", {9, 4}), std::invalid_argument);
  EXPECT_THROW(RotationGrid::from_name("spiral", {}), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::conventions
