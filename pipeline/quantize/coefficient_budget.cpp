#include "pipeline/quantize/coefficient_budget.h"

#include <numeric>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"

namespace trillium::pipeline {

std::string Budget::describe() const {
  switch (kind) {
    case Kind::kKeep:
      return fmt::format("keep {} nodes ({} coefficients)", keep, 20 + 3 * keep);
    case Kind::kError:
      return fmt::format("relative L2 error <= {:g}", error);
    case Kind::kDense:
      return fmt::format("dense level {} ({} coefficients)", dense_level,
                         basis::TreeShape{dense_level}.leaf_count());
  }
  return "?";
}

uint32_t lift_wavelet_id(uint32_t id, int from_level, int to_level) {
  if (from_level > to_level || from_level < 1) {
    throw std::invalid_argument(
        fmt::format("cannot lift wavelet ids from level {} to {}", from_level, to_level));
  }
  const basis::NodePath p = basis::decode_node(basis::TreeShape{from_level - 1}, id);
  return basis::encode_node(basis::TreeShape{to_level - 1}, p);
}

namespace {

// Nodes whose detail energy is below this fraction of the function's are the rounding of a
// function with no detail there (V = 1 on an unoccluded texel, 1 +- 1e-7 in float): they hold
// nothing a renderer can see, and would cost a node each and be quantized as noise.
constexpr double kNegligibleEnergy = 1e-12;

void drop_negligible(basis::SparseWavelets& f, double energy, double* dropped) {
  size_t out = 0;
  for (size_t k = 0; k < f.nodes.size(); ++k) {
    const auto& d = f.details[k];
    const double e = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (e <= kNegligibleEnergy * energy) {
      *dropped += e;
      continue;
    }
    f.nodes[out] = f.nodes[k];
    f.details[out] = d;
    ++out;
  }
  f.nodes.resize(out);
  f.details.resize(out);
}

}  // namespace

BudgetResult apply_budget(std::span<const float> leaf_means, int bake_level, const Budget& budget) {
  const basis::HaarBasis& b = basis::HaarBasis::at_level(bake_level);
  if (leaf_means.size() != b.size()) {
    throw std::invalid_argument(fmt::format("{} leaf means for a level-{} function ({} leaves)",
                                            leaf_means.size(), bake_level, b.size()));
  }
  std::vector<double> means(leaf_means.begin(), leaf_means.end());
  const std::vector<double> dense = b.analyse_means(means);
  BudgetResult r;
  for (double c : dense) r.energy += c * c;
  basis::SparseWavelets kept;
  switch (budget.kind) {
    case Budget::Kind::kKeep:
    case Budget::Kind::kError: {
      basis::Truncation t;
      kept = budget.kind == Budget::Kind::kKeep ? basis::keep_largest(b, dense, budget.keep, &t)
                                                : basis::keep_to_error(b, dense, budget.error, &t);
      r.dropped_energy = t.dropped_energy;
      drop_negligible(kept, r.energy, &r.dropped_energy);
      break;
    }
    case Budget::Kind::kDense: {
      if (budget.dense_level > bake_level || budget.dense_level < 0) {
        throw std::invalid_argument(fmt::format("dense level {} is finer than the bake level {}",
                                                budget.dense_level, bake_level));
      }
      const basis::HaarBasis& coarse = basis::HaarBasis::at_level(budget.dense_level);
      const std::vector<double> cm =
          basis::coarsen_leaf_means(means, bake_level, budget.dense_level);
      const std::vector<double> cc = coarse.analyse_means(cm);
      for (int r0 = 0; r0 < basis::kRootCount; ++r0) kept.roots[r0] = cc[r0];
      kept.nodes.resize(coarse.wavelet_count());
      std::iota(kept.nodes.begin(), kept.nodes.end(), 0u);
      kept.details.resize(coarse.wavelet_count());
      double kept_energy = 0;
      for (double c : cc) kept_energy += c * c;
      for (uint32_t w = 0; w < coarse.wavelet_count(); ++w) {
        for (int l = 0; l < 3; ++l) kept.details[w][l] = cc[basis::kRootCount + 3 * w + l];
      }
      // Orthogonal projection: what is dropped is the difference of the energies.
      r.dropped_energy = std::max(0.0, r.energy - kept_energy);
      break;
    }
  }
  r.function = basis::convert<float>(kept);
  return r;
}

}  // namespace trillium::pipeline
