#include "pipeline/reference/piecewise_constant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trillium::reference {

Distribution1D::Distribution1D(std::vector<double> weights) : weights_(std::move(weights)) {
  cdf_.resize(weights_.size() + 1);
  cdf_[0] = 0.0;
  for (size_t i = 0; i < weights_.size(); ++i) {
    const double w = weights_[i];
    if (!(w >= 0.0) || !std::isfinite(w)) {
      throw std::invalid_argument("Distribution1D: weight " + std::to_string(i) + " is " +
                                  std::to_string(w) + ", expected a finite value >= 0");
    }
    cdf_[i + 1] = cdf_[i] + w;
  }
}

double Distribution1D::probability(size_t i) const {
  const double t = total();
  return t > 0.0 ? weights_[i] / t : 0.0;
}

size_t Distribution1D::sample(double u, double* remapped) const {
  const double target = u * total();
  // First cdf entry above the target; zero-weight cells have cdf[i] == cdf[i + 1] and are
  // skipped by upper_bound.
  auto it = std::upper_bound(cdf_.begin() + 1, cdf_.end(), target);
  size_t i = size_t(it - cdf_.begin()) - 1;
  if (i >= weights_.size()) {
    // u rounded onto total(): the last cell with weight.
    i = weights_.size() - 1;
    while (i > 0 && weights_[i] == 0.0) --i;
  }
  if (remapped) {
    const double w = weights_[i];
    *remapped = w > 0.0 ? std::clamp((target - cdf_[i]) / w, 0.0, std::nextafter(1.0, 0.0)) : 0.0;
  }
  return i;
}

Distribution2D::Distribution2D(const std::vector<double>& weights, size_t rows, size_t cols)
    : cols_(cols) {
  if (weights.size() != rows * cols) throw std::invalid_argument("Distribution2D: size mismatch");
  std::vector<double> row_totals(rows);
  conditional_.reserve(rows);
  for (size_t r = 0; r < rows; ++r) {
    conditional_.emplace_back(
        std::vector<double>(weights.begin() + r * cols, weights.begin() + (r + 1) * cols));
    row_totals[r] = conditional_.back().total();
  }
  rows_ = Distribution1D(std::move(row_totals));
}

double Distribution2D::probability(size_t row, size_t col) const {
  const double t = total();
  return t > 0.0 ? conditional_[row].weight(col) / t : 0.0;
}

void Distribution2D::sample(double u_row, double u_col, size_t* row, size_t* col, double* r_row,
                            double* r_col) const {
  *row = rows_.sample(u_row, r_row);
  *col = conditional_[*row].sample(u_col, r_col);
}

}  // namespace trillium::reference
