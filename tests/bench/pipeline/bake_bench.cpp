// The visibility bake's throughput beside raw Embree on the same rays, in the same run
// (issue #4: the bake should reach >= 80% of it). Scene: the golden bunny on its ground plane
// (tests/data/golden/bunny-forest), texels of its 256^2 atlas, level 5, 2 x 2 rays per leaf.
//
//   bake   bake_visibility(): ray generation (frames, horizon clipping), Embree streams of 1024
//          coherent rays, accumulation of the leaf means
//   raw    the same rays, generated beforehand, through the same Embree streams only
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include "format/scene/scene.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/parameterize/atlas.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/visibility/visibility_bake.h"

namespace {

using namespace trillium;

struct Setup {
  pipeline::LoadedScene scene;
  std::unique_ptr<pipeline::EmbreeScene> embree;
  std::vector<pipeline::SurfaceSample> samples;
  std::vector<std::vector<RTCRay>> rays;  // per sample
  uint64_t ray_count = 0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup s;
    s.scene = pipeline::import_scene(scene::load_scene(
        std::string(TRILLIUM_SOURCE_DIR) + "/tests/data/golden/bunny-forest/scene.json"));
    s.embree = std::make_unique<pipeline::EmbreeScene>(s.scene.meshes);
    pipeline::parameterize::AtlasOptions opt;
    opt.resolution = 256;
    const auto atlases = pipeline::parameterize::build_atlases(s.scene.meshes, opt);
    const auto& bunny = atlases[0];
    for (size_t i = 0; i < bunny.samples.size(); i += bunny.samples.size() / 256) {
      const auto& t = bunny.samples[i];
      s.samples.push_back({t.position, t.geometric_normal, t.frame.n, t.frame.t});
    }
    const pipeline::LeafQuadrature q = pipeline::make_leaf_quadrature(5, 2);
    for (const auto& smp : s.samples) {
      s.rays.emplace_back();
      pipeline::generate_visibility_rays(q, smp, s.rays.back());
      s.ray_count += s.rays.back().size();
    }
    return s;
  }();
  return s;
}

void run_raw(const Setup& s, size_t i, std::vector<RTCRay>& buffer) {
  const std::vector<RTCRay>& r = s.rays[i];
  for (size_t k = 0; k < r.size(); k += 1024) {
    const size_t n = std::min<size_t>(1024, r.size() - k);
    buffer.assign(r.begin() + long(k), r.begin() + long(k + n));
    s.embree->occluded(buffer, true);
  }
}

// Both in one run, alternating, so machine load affects them alike.
void BM_BakeVersusRawEmbree(benchmark::State& state) {
  const Setup& s = setup();
  const bool threaded = state.range(0) != 0;
  const pipeline::LeafQuadrature q = pipeline::make_leaf_quadrature(5, 2);
  double bake_s = 0, raw_s = 0;
  uint64_t bake_rays = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    std::atomic<uint64_t> rays{0};
    auto bake_one = [&](size_t i) {
      std::vector<float> means(q.leaf_count());
      pipeline::VisibilityCounters c;
      pipeline::bake_visibility(*s.embree, q, s.samples[i], means, &c);
      rays += c.rays;
    };
    if (threaded) {
      tbb::parallel_for(size_t(0), s.samples.size(), bake_one);
    } else {
      for (size_t i = 0; i < s.samples.size(); ++i) bake_one(i);
    }
    auto t1 = std::chrono::steady_clock::now();
    auto raw_one = [&](size_t i) {
      std::vector<RTCRay> buffer;
      run_raw(s, i, buffer);
    };
    if (threaded) {
      tbb::parallel_for(size_t(0), s.samples.size(), raw_one);
    } else {
      for (size_t i = 0; i < s.samples.size(); ++i) raw_one(i);
    }
    auto t2 = std::chrono::steady_clock::now();
    bake_s += std::chrono::duration<double>(t1 - t0).count();
    raw_s += std::chrono::duration<double>(t2 - t1).count();
    bake_rays += rays;
  }
  const double n = double(state.iterations());
  state.counters["rays"] = double(s.ray_count);
  state.counters["bake_Mrays_s"] = double(bake_rays) / bake_s * 1e-6;
  state.counters["raw_Mrays_s"] = double(s.ray_count) * n / raw_s * 1e-6;
  state.counters["bake_vs_raw"] = (double(bake_rays) / bake_s) / (double(s.ray_count) * n / raw_s);
}
BENCHMARK(BM_BakeVersusRawEmbree)
    ->Arg(0)
    ->Arg(1)
    ->ArgNames({"threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
