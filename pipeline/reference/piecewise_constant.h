// Piecewise-constant distributions over cells (1-D) and over a grid of cells (2-D), for
// importance sampling by tabulated weights (the environment map's texels).
//
// Layout: Distribution1D keeps the n weights as given (non-negative, finite) and the running
// sums cdf[0..n] (cdf[0] = 0, cdf[n] = total). Cells of zero weight are never chosen. The 2-D
// form is a marginal over rows and one conditional Distribution1D per row (row-major weights,
// row 0 first).
#pragma once

#include <cstddef>
#include <vector>

namespace trillium::reference {

class Distribution1D {
 public:
  Distribution1D() = default;
  // Throws std::invalid_argument for a negative or non-finite weight.
  explicit Distribution1D(std::vector<double> weights);

  size_t size() const { return weights_.size(); }
  double total() const { return cdf_.empty() ? 0.0 : cdf_.back(); }
  double weight(size_t i) const { return weights_[i]; }
  // Probability of cell i: weight / total (0 when total is 0).
  double probability(size_t i) const;
  // The cell u in [0, 1) falls in (cdf[i] <= u total < cdf[i + 1]), and u's position inside it
  // rescaled to [0, 1) (for reuse as a fresh uniform). Requires total() > 0.
  size_t sample(double u, double* remapped = nullptr) const;

 private:
  std::vector<double> weights_;
  std::vector<double> cdf_;
};

class Distribution2D {
 public:
  Distribution2D() = default;
  // weights: rows x cols, row-major.
  Distribution2D(const std::vector<double>& weights, size_t rows, size_t cols);

  double total() const { return rows_.total(); }
  size_t rows() const { return rows_.size(); }
  size_t cols() const { return cols_; }
  double probability(size_t row, size_t col) const;
  // Picks (row, col) from two uniforms; returns the remapped uniforms inside the cell.
  void sample(double u_row, double u_col, size_t* row, size_t* col, double* r_row,
              double* r_col) const;

 private:
  size_t cols_ = 0;
  Distribution1D rows_;
  std::vector<Distribution1D> conditional_;
};

}  // namespace trillium::reference
