// The reference renderer's cost per sample, by sampler (issue #13: Sobol points must buy their
// variance reduction at about the same cost per sample as independent ones).
//
//   sampler    PixelSampler::sample() alone: the uniforms of one camera sample
//   render     render() of the golden bunny-forest at 64 x 64, 16 spp, one thread: camera
//              samples per second (each a light and a BRDF sample with two shadow rays)
#include <string>

#include <benchmark/benchmark.h>

#include "format/scene/scene.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"
#include "pipeline/reference/sampler.h"

namespace {

using namespace trillium;

void BM_Sampler(benchmark::State& state) {
  const auto kind = reference::SamplerKind(state.range(0));
  uint64_t pixel = 0;
  double sink = 0.0;
  for (auto _ : state) {
    reference::PixelSampler s(kind, 1, pixel++);
    for (uint32_t k = 0; k < 64; ++k) sink += s.sample(k).brdf.x;
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.SetLabel(reference::sampler_name(kind));
}
BENCHMARK(BM_Sampler)
    ->Arg(int(reference::SamplerKind::kOwenSobol))
    ->Arg(int(reference::SamplerKind::kIndependent));

void BM_Render(benchmark::State& state) {
  static const scene::Scene desc = scene::load_scene(std::string(TRILLIUM_SOURCE_DIR) +
                                                     "/tests/data/golden/bunny-forest/scene.json");
  static const pipeline::LoadedScene scene = pipeline::import_scene(desc);
  static const reference::Lighting lighting = reference::Lighting::load(desc.environment);
  reference::RenderOptions o;
  o.width = o.height = 64;
  o.spp = 16;
  o.threads = 1;
  o.sampler = reference::SamplerKind(state.range(0));
  double seconds = 0.0;
  int64_t samples = 0;
  for (auto _ : state) {
    reference::RenderStats stats;
    benchmark::DoNotOptimize(reference::render(scene, lighting, o, &stats));
    seconds += stats.seconds;
    samples += stats.camera_samples;
  }
  state.counters["samples_per_s"] = double(samples) / seconds;
  state.SetLabel(reference::sampler_name(o.sampler));
}
BENCHMARK(BM_Render)
    ->Arg(int(reference::SamplerKind::kOwenSobol))
    ->Arg(int(reference::SamplerKind::kIndependent))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
