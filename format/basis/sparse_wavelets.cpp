#include "format/basis/sparse_wavelets.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace trillium::basis {
namespace {

void check_size(const HaarBasis& basis, size_t n) {
  if (n != basis.size()) {
    throw std::invalid_argument("dense coefficient vector of " + std::to_string(n) +
                                " entries, level " + std::to_string(basis.level()) + " needs " +
                                std::to_string(basis.size()));
  }
}

double node_energy(std::span<const double> dense, uint32_t w) {
  const double* d = &dense[kRootCount + 3 * size_t{w}];
  return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
}

// Builds the sparse function from the chosen wavelet ids (any order).
SparseWavelets gather(std::span<const double> dense, std::vector<uint32_t> chosen) {
  SparseWavelets s;
  for (int r = 0; r < kRootCount; ++r) s.roots[r] = dense[r];
  std::sort(chosen.begin(), chosen.end());
  s.nodes = std::move(chosen);
  s.details.resize(s.nodes.size());
  for (size_t i = 0; i < s.nodes.size(); ++i) {
    const double* d = &dense[kRootCount + 3 * size_t{s.nodes[i]}];
    s.details[i] = {d[0], d[1], d[2]};
  }
  return s;
}

// Non-zero nodes sorted by decreasing energy, ties by increasing id (deterministic).
std::vector<uint32_t> ranked_nodes(const HaarBasis& basis, std::span<const double> dense,
                                   std::vector<double>& energy) {
  energy.resize(basis.wavelet_count());
  std::vector<uint32_t> order;
  for (uint32_t w = 0; w < basis.wavelet_count(); ++w) {
    energy[w] = node_energy(dense, w);
    if (energy[w] > 0.0) order.push_back(w);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return energy[a] > energy[b]; });
  return order;
}

double total_energy(std::span<const double> dense) {
  double e = 0.0;
  for (double c : dense) e += c * c;
  return e;
}

}  // namespace

double Truncation::relative_error() const {
  return total_energy > 0.0 ? std::sqrt(std::max(dropped_energy, 0.0) / total_energy) : 0.0;
}

SparseWavelets sparsify(const HaarBasis& basis, std::span<const double> dense) {
  check_size(basis, dense.size());
  std::vector<uint32_t> chosen;
  for (uint32_t w = 0; w < basis.wavelet_count(); ++w) {
    if (node_energy(dense, w) > 0.0) chosen.push_back(w);
  }
  return gather(dense, std::move(chosen));
}

std::vector<double> densify(const HaarBasis& basis, const SparseWavelets& sparse) {
  std::vector<double> dense(basis.size(), 0.0);
  for (int r = 0; r < kRootCount; ++r) dense[r] = sparse.roots[r];
  for (size_t i = 0; i < sparse.nodes.size(); ++i) {
    const uint32_t w = sparse.nodes[i];
    if (w >= basis.wavelet_count()) {
      throw std::out_of_range("sparse node " + std::to_string(w) + " beyond level " +
                              std::to_string(basis.level()));
    }
    for (int l = 0; l < 3; ++l) dense[kRootCount + 3 * size_t{w} + l] = sparse.details[i][l];
  }
  return dense;
}

SparseWavelets keep_largest(const HaarBasis& basis, std::span<const double> dense, size_t k,
                            Truncation* report) {
  check_size(basis, dense.size());
  std::vector<double> energy;
  std::vector<uint32_t> order = ranked_nodes(basis, dense, energy);
  const size_t keep = std::min(k, order.size());
  double dropped = 0.0;
  // Sum the dropped tail smallest-first, for accuracy.
  for (size_t i = order.size(); i-- > keep;) dropped += energy[order[i]];
  order.resize(keep);
  if (report) *report = Truncation{keep, total_energy(dense), dropped};
  return gather(dense, std::move(order));
}

SparseWavelets keep_to_error(const HaarBasis& basis, std::span<const double> dense, double eps,
                             Truncation* report) {
  check_size(basis, dense.size());
  if (!(eps >= 0.0)) throw std::invalid_argument("error target must be >= 0");
  std::vector<double> energy;
  std::vector<uint32_t> order = ranked_nodes(basis, dense, energy);
  const double total = total_energy(dense);
  const double budget = eps * eps * total;
  // Drop from the smallest while the dropped energy stays within budget.
  double dropped = 0.0;
  size_t keep = order.size();
  while (keep > 0 && dropped + energy[order[keep - 1]] <= budget) {
    dropped += energy[order[keep - 1]];
    --keep;
  }
  order.resize(keep);
  if (report) *report = Truncation{keep, total, dropped};
  return gather(dense, std::move(order));
}

}  // namespace trillium::basis
