// What each baked function keeps: the budget of issue #4 (`--coeffs K`, `--error E` per
// function, or dense at a level like the paper's 80), applied to leaf means at the bake level.
//
//   kKeep   the K nodes of largest energy (3 coefficients each; the 20 roots always kept)
//   kError  the fewest nodes whose relative L2 error is <= E (top-down by energy)
//   Both drop nodes with less than 1e-12 of the function's energy: rounding, not detail (an
//   unoccluded texel's V = 1 keeps only its roots).
//   kDense  every coefficient at level l <= bake level (the area-weighted average of the bake's
//           leaves onto level l, i.e. the orthogonal projection): 20 * 4^l coefficients
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "format/basis/sparse_wavelets.h"

namespace trillium::pipeline {

struct Budget {
  enum class Kind { kKeep, kError, kDense };
  Kind kind = Kind::kKeep;
  size_t keep = 128;
  double error = 0.01;
  int dense_level = 1;

  // The level the stored function lives at, for functions baked at `bake_level`.
  int stored_level(int bake_level) const { return kind == Kind::kDense ? dense_level : bake_level; }
  std::string describe() const;  // "keep 128 nodes", "error 1%", "dense level 1 (80 coefficients)"
};

struct BudgetResult {
  basis::SparseWaveletsF function;  // at stored_level()
  double energy = 0.0;              // of the full function at the bake level
  double dropped_energy = 0.0;      // what the budget removed (before quantization)
};

// leaf_means: the function's means on the leaves of `bake_level`.
BudgetResult apply_budget(std::span<const float> leaf_means, int bake_level, const Budget& budget);

// The id of a wavelet node of a level-`from` basis in the numbering of a finer level-`to` basis
// (the same triangle; to >= from).
uint32_t lift_wavelet_id(uint32_t id, int from_level, int to_level);

}  // namespace trillium::pipeline
