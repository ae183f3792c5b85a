#include "pipeline/lighting/light_table.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "format/basis/haar_basis.h"
#include "format/basis/sparse_wavelets.h"
#include "format/conventions/octahedral_map.h"
#include "pipeline/common/progress.h"

namespace trillium::pipeline {

PacketSet packets_for_level(const std::vector<std::vector<glm::dvec3>>& chain, int base_size,
                            int level) {
  // A leaf at `level` is about sqrt(4 pi / (20 4^level)) across; packets at most 1/8 of that.
  const double leaf = std::sqrt(4 * std::numbers::pi / (20.0 * std::pow(4.0, level)));
  const double want = leaf / 8;
  int m = 0;
  while (m + 1 < int(chain.size()) && std::sqrt(conventions::octahedral_texel_solid_angle(
                                          std::max(base_size >> (m + 1), 1))) <= want) {
    ++m;
  }
  const int n = std::max(base_size >> m, 1);
  const double omega = conventions::octahedral_texel_solid_angle(n);
  PacketSet p;
  const auto& texels = chain[size_t(m)];
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::dvec3 mean = texels[size_t(j) * n + i];
      if (mean == glm::dvec3(0.0)) continue;
      p.directions.emplace_back(
          conventions::octahedral_direction(glm::dvec2((i + 0.5) / n, (j + 0.5) / n)));
      p.power.push_back(mean * omega);
    }
  }
  return p;
}

std::vector<glm::dvec3> project_rotated(const PacketSet& packets, const glm::dmat3& r, int level) {
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(level);
  std::vector<glm::dvec3> integral(tree.leaf_count(), glm::dvec3(0.0));
  const glm::dmat3 rt = glm::transpose(r);  // map frame -> local
  for (size_t k = 0; k < packets.directions.size(); ++k) {
    const uint32_t leaf = tree.locate_leaf(rt * glm::dvec3(packets.directions[k]));
    integral[leaf] += packets.power[k];
  }
  for (uint32_t t = 0; t < tree.leaf_count(); ++t) integral[t] /= tree.leaf_areas()[t];
  return integral;
}

format::RotationTable build_light_table(const std::vector<std::vector<glm::dvec3>>& chain,
                                        int base_size, const LightTableOptions& opt) {
  const basis::HaarBasis& basis = basis::HaarBasis::at_level(opt.level);
  const PacketSet packets = packets_for_level(chain, base_size, opt.level);
  const uint32_t samples = opt.grid.size();
  std::vector<basis::SparseWaveletsF> items(size_t(samples) * 3);
  Progress progress(fmt::format("light table: {} rotations", samples), samples);
  std::unique_ptr<tbb::global_control> limit;
  if (opt.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  opt.threads);
  }
  // Each rotation writes its own three items: the result is the same for any thread count.
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, samples, 8),
                    [&](const tbb::blocked_range<uint32_t>& range) {
                      std::vector<double> channel(basis.size());
                      for (uint32_t s = range.begin(); s != range.end(); ++s) {
                        const std::vector<glm::dvec3> means =
                            project_rotated(packets, opt.grid.rotation(s), opt.level);
                        for (int c = 0; c < 3; ++c) {
                          for (uint32_t t = 0; t < basis.size(); ++t) channel[t] = means[t][c];
                          const std::vector<double> dense = basis.analyse_means(channel);
                          basis::SparseWavelets all;
                          for (int r = 0; r < basis::kRootCount; ++r) all.roots[r] = dense[r];
                          all.nodes.resize(basis.wavelet_count());
                          all.details.resize(basis.wavelet_count());
                          for (uint32_t w = 0; w < basis.wavelet_count(); ++w) {
                            all.nodes[w] = w;
                            for (int l = 0; l < 3; ++l)
                              all.details[w][l] = dense[basis::kRootCount + 3 * w + l];
                          }
                          items[size_t(s) * 3 + c] = basis::convert<float>(all);
                        }
                        progress.advance();
                      }
                    });
  progress.finish();
  std::vector<int> edges;
  for (int d = 0; d <= opt.level; ++d) edges.push_back(d);
  format::RotationTable table;
  table.grid = opt.grid.name();
  table.dims = opt.grid.dims();
  table.coefficients = format::encode_set(opt.level, items, opt.encoding, edges, /*dense=*/true);
  return table;
}

}  // namespace trillium::pipeline
