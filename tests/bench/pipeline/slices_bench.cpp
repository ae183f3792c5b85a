// The bake's BRDF slices: a lobe's whole view grid projected slice by slice against one slice per
// mirror orbit, the others reflected (pipeline/slices/slice_mirrors.h). The grid is 16 x 16 at
// level 4, with the quadrature the bake gives a 16-grid (the preset's 8 points a side, 512^2
// samples); a metal at roughness 0.3. Items are slices: the second row's rate is its cost per
// slice of the grid, so the ratio of the two rows is what the orbits save: 72 of 256 slices
// projected, measured 18.1 against 5.2 s a grid on one core (3.5x; December 25).
#include <vector>

#include <benchmark/benchmark.h>

#include "format/conventions/view_grid.h"
#include "pipeline/slices/slice_mirrors.h"
#include "pipeline/slices/slice_projection.h"

namespace {

using namespace trillium;

constexpr uint32_t kViews = 16;
constexpr int kLevel = 4;

const pipeline::LobeModel& metal() {
  static const pipeline::LobeModel lobe = pipeline::LobeModel::mr_uniform(false, 1.0, 0.3);
  return lobe;
}

glm::dvec3 view_of(uint32_t slice) {
  return conventions::slice_view(slice % kViews, slice / kViews, kViews);
}

void BM_GridSliceBySlice(benchmark::State& state) {
  double sink = 0.0;
  for (auto _ : state) {
    for (uint32_t slice = 0; slice < kViews * kViews; ++slice)
      sink += pipeline::project_slice(metal(), view_of(slice), kLevel)[0];
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kViews * kViews);
}
BENCHMARK(BM_GridSliceBySlice)->Unit(benchmark::kMillisecond);

void BM_GridOnePerMirrorOrbit(benchmark::State& state) {
  const pipeline::LeafMirrors mirrors(kLevel);
  const auto orbits = pipeline::slice_orbits(kViews);
  double sink = 0.0;
  for (auto _ : state) {
    for (const std::vector<pipeline::MirroredSlice>& orbit : orbits) {
      const std::vector<double> first =
          pipeline::project_slice(metal(), view_of(orbit.front().slice), kLevel);
      for (const pipeline::MirroredSlice& s : orbit) sink += mirrors.reflect(first, s)[0];
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * kViews * kViews);
  state.counters["projected"] = double(orbits.size());
}
BENCHMARK(BM_GridOnePerMirrorOrbit)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
