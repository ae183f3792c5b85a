// The float rotation-grid lookup the shaders mirror (runtime/scene/rotation_lookup.h) against
// RotationGrid's double lookup, on random rotations.
//
// Interpolation: the blends agree as functions, sum_s w_s [s], to 2e-4 in every sample's
// weight (float rounding of the angles, ~1e-6 rad, times the grid's 1 / step); where the double
// lookup puts the axis on another geodesic triangle (within float rounding of an edge) or the
// rotation is within 1e-3 rad of the euler grid's gimbal, the two may pick different cells, so
// at most 0.2% of the rotations may differ. Nearest: the same sample but for ties (at most 0.2%).
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include "format/conventions/rotation_grid.h"
#include "runtime/scene/rotation_lookup.h"

namespace trillium::runtime {
namespace {

using conventions::RotationGrid;

std::map<uint32_t, double> as_map(const conventions::RotationWeights& w) {
  std::map<uint32_t, double> m;
  for (int i = 0; i < w.count; ++i) m[w.sample[size_t(i)]] += w.weight[size_t(i)];
  return m;
}

std::map<uint32_t, double> as_map(const RotationBlend& w) {
  std::map<uint32_t, double> m;
  for (int i = 0; i < w.count; ++i) m[w.sample[size_t(i)]] += w.weight[size_t(i)];
  return m;
}

double max_difference(const std::map<uint32_t, double>& a, const std::map<uint32_t, double>& b) {
  double d = 0.0;
  for (const auto& [s, w] : a) d = std::max(d, std::fabs(w - (b.count(s) ? b.at(s) : 0.0)));
  for (const auto& [s, w] : b) d = std::max(d, std::fabs(w - (a.count(s) ? a.at(s) : 0.0)));
  return d;
}

void check_grid(const RotationGrid& grid) {
  const RotationTables tables = build_rotation_tables(grid);
  ASSERT_EQ(tables.samples, grid.size());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  const int trials = 4000;
  int interp_mismatch = 0, nearest_mismatch = 0;
  double worst = 0.0;
  for (int i = 0; i < trials; ++i) {
    const glm::dquat q = glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng)));
    const glm::dmat3 r = glm::mat3_cast(q);
    const glm::mat3 rf(r);
    const double d =
        max_difference(as_map(grid.interpolate(r)), as_map(rotation_lookup(tables, rf, true)));
    if (d > 2e-4) {
      ++interp_mismatch;
    } else {
      worst = std::max(worst, d);
    }
    const RotationBlend n = rotation_lookup(tables, rf, false);
    ASSERT_EQ(n.count, 1);
    EXPECT_EQ(n.weight[0], 1.0f);
    if (n.sample[0] != grid.nearest(r).sample[0]) ++nearest_mismatch;
  }
  EXPECT_LE(interp_mismatch, trials / 500)
      << grid.name() << ": worst agreeing weight difference " << worst;
  EXPECT_LE(nearest_mismatch, trials / 500) << grid.name();
  EXPECT_LT(worst, 2e-4);
}

TEST(RotationLookup, EulerZyzMatchesTheDoubleGrid) {
  check_grid(RotationGrid::euler(12, 7, 10));
}

TEST(RotationLookup, HopfIcosaMatchesTheDoubleGrid) {
  check_grid(RotationGrid::hopf(2, 12));
}

TEST(RotationLookup, GridSamplesAreTheirOwnNearest) {
  for (const RotationGrid& grid : {RotationGrid::euler(6, 4, 6), RotationGrid::hopf(1, 8)}) {
    const RotationTables tables = build_rotation_tables(grid);
    int wrong = 0;
    for (uint32_t s = 0; s < grid.size(); ++s) {
      // Off the euler grid's poles (where several samples are one rotation).
      const glm::dmat3 r = grid.rotation(s);
      if (grid.kind() == RotationGrid::Kind::kEulerZyz && std::fabs(r[2][2]) > 0.999) continue;
      if (rotation_lookup(tables, glm::mat3(r), false).sample[0] != s) ++wrong;
    }
    EXPECT_EQ(wrong, 0) << grid.name();
  }
}

}  // namespace
}  // namespace trillium::runtime
