#include "pipeline/quantize/coefficient_budget.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"

namespace trillium::pipeline {
namespace {

std::vector<float> smooth_function(int level) {
  const auto& t = basis::GeodesicTree::at_level(level);
  std::vector<float> m(t.leaf_count());
  for (uint32_t i = 0; i < t.leaf_count(); ++i) {
    const glm::dvec3 d = t.centre(t.leaf_node(i));
    m[i] = static_cast<float>(d.z > 0 ? 1.0 - 0.5 * (d.x > 0.4 && d.y > 0) : 0.0);
  }
  return m;
}

TEST(CoefficientBudget, DenseLevelIsTheOrthogonalProjection) {
  const auto means = smooth_function(5);
  const BudgetResult r = apply_budget(means, 5, {Budget::Kind::kDense, 0, 0, 1});
  EXPECT_EQ(r.function.nodes.size(), 20u);  // level 1: 20 internal nodes, 80 coefficients
  // The dropped energy equals the squared L2 distance between the level-5 function and its
  // level-1 average, computed directly on the leaves.
  const auto coarse =
      basis::coarsen_leaf_means(std::vector<double>(means.begin(), means.end()), 5, 1);
  const auto& t = basis::GeodesicTree::at_level(5);
  double d2 = 0;
  for (uint32_t i = 0; i < t.leaf_count(); ++i) {
    const double diff = means[i] - coarse[i / 256];
    d2 += t.leaf_areas()[i] * diff * diff;
  }
  EXPECT_NEAR(r.dropped_energy, d2, 1e-9 * r.energy);
}

// Each wavelet node's energy (the sum of its 3 squared coefficients), by wavelet id.
std::vector<double> node_energies(const std::vector<float>& means, int level) {
  const basis::HaarBasis& b = basis::HaarBasis::at_level(level);
  const std::vector<double> dense =
      b.analyse_means(std::vector<double>(means.begin(), means.end()));
  std::vector<double> energy(b.wavelet_count(), 0.0);
  for (uint32_t w = 0; w < b.wavelet_count(); ++w) {
    for (int l = 0; l < 3; ++l) {
      const double c = dense[basis::kRootCount + 3 * w + l];
      energy[w] += c * c;
    }
  }
  return energy;
}

// No node left out has more energy than a node kept.
void expect_largest_by_energy(const std::vector<double>& energy,
                              const std::vector<uint32_t>& kept) {
  std::vector<bool> is_kept(energy.size(), false);
  double least_kept = INFINITY;
  for (uint32_t w : kept) {
    is_kept[w] = true;
    least_kept = std::min(least_kept, energy[w]);
  }
  double most_dropped = 0.0;
  for (size_t w = 0; w < energy.size(); ++w) {
    if (!is_kept[w]) most_dropped = std::max(most_dropped, energy[w]);
  }
  EXPECT_GE(least_kept, most_dropped);
}

// What coefficient_budget.h promises: --coeffs keeps the K nodes of largest energy, --error the
// fewest nodes whose relative L2 error reaches the target. These fail if the budget ranks nodes
// by anything but their energy (by id, by one coefficient, in the wrong order), and the last
// fails if --error keeps one node more than it needs (its stop test off by one).
TEST(CoefficientBudget, KeepAndErrorBudgets) {
  const auto means = smooth_function(5);
  const std::vector<double> energy = node_energies(means, 5);
  const BudgetResult k = apply_budget(means, 5, {Budget::Kind::kKeep, 64});
  EXPECT_EQ(k.function.nodes.size(), 64u);
  expect_largest_by_energy(energy, k.function.nodes);
  const BudgetResult e = apply_budget(means, 5, {Budget::Kind::kError, 0, 0.05});
  EXPECT_LE(std::sqrt(e.dropped_energy / e.energy), 0.05);
  expect_largest_by_energy(energy, e.function.nodes);
  // One node fewer (the best n - 1: the largest by energy) misses the target.
  ASSERT_FALSE(e.function.nodes.empty());
  std::vector<double> sorted = energy;
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  const size_t fewer = e.function.nodes.size() - 1;
  const double dropped_by_fewer = std::accumulate(sorted.begin() + fewer, sorted.end(), 0.0);
  EXPECT_GT(std::sqrt(dropped_by_fewer / e.energy), 0.05);
}

TEST(CoefficientBudget, LiftedIdsNameTheSameTriangle) {
  const auto& b2 = basis::HaarBasis::at_level(2);
  const auto& b5 = basis::HaarBasis::at_level(5);
  for (uint32_t w = 0; w < b2.wavelet_count(); ++w) {
    const uint32_t lifted = lift_wavelet_id(w, 2, 5);
    const uint32_t n2 = b2.tree_node_of_wavelet(w), n5 = b5.tree_node_of_wavelet(lifted);
    for (int k = 0; k < 3; ++k) {
      ASSERT_EQ(b2.tree().corner(n2, k), b5.tree().corner(n5, k));
    }
  }
}

}  // namespace
}  // namespace trillium::pipeline
