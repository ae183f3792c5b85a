#include "format/basis/projection.h"

#include <string>

namespace trillium::basis {

std::vector<double> coarsen_leaf_means(std::span<const double> fine_means, int fine_level,
                                       int coarse_level) {
  if (coarse_level > fine_level || coarse_level < 0) {
    throw std::invalid_argument("coarsen_leaf_means: level " + std::to_string(coarse_level) +
                                " is not coarser than " + std::to_string(fine_level));
  }
  const GeodesicTree& fine = GeodesicTree::at_level(fine_level);
  if (fine_means.size() != fine.leaf_count()) {
    throw std::invalid_argument("coarsen_leaf_means: expected " +
                                std::to_string(fine.leaf_count()) + " means");
  }
  const uint32_t group = static_cast<uint32_t>(pow4(fine_level - coarse_level));
  const uint32_t coarse_count = fine.leaf_count() / group;
  const auto areas = fine.leaf_areas();
  std::vector<double> out(coarse_count);
  for (uint32_t k = 0; k < coarse_count; ++k) {
    double integral = 0.0, area = 0.0;
    for (uint32_t i = k * group; i < (k + 1) * group; ++i) {
      integral += fine_means[i] * areas[i];
      area += areas[i];
    }
    out[k] = integral / area;
  }
  return out;
}

}  // namespace trillium::basis
