// Frame time per mode at 1280 x 720 on the GL device found (./run bench; llvmpipe here, so read
// the relative costs of the modes), with each image's quality beside its speed: the relative L2
// difference of its linear RGB from the wavelet-lookup image at every band (over covered
// pixels), i.e. what a mode or budget gives up against the all-frequency lookup.
//
// Scene: the analytic sphere on a ground plane (tests/runtime/scene/analytic_scene.h) at level
// TRILLIUM_BENCH_LEVEL (default 3; tests/gpu/run_gpu_bench.sh measures level 5 on a GPU).
// Memory vs speed: V in the archive's snorm16 (decoded in the shader) against float32.
// Time: GPU time of the three passes from timer queries (manual time), after one warm-up frame
// (the shader compile). TRILLIUM_BENCH_SIZE=WxH overrides the size.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "runtime/gl/context.h"
#include "runtime/render/renderer.h"
#include "tests/runtime/scene/analytic_scene.h"

namespace trillium {
namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

runtime::ImageSpec bench_spec() {
  runtime::ImageSpec s;
  s.width = 1280;
  s.height = 720;
  if (const char* v = std::getenv("TRILLIUM_BENCH_SIZE"))
    std::sscanf(v, "%dx%d", &s.width, &s.height);
  s.camera.position = {1.5, 1.15, 2.1};
  s.camera.target = {0.0, 0.35, 0.0};
  s.camera.fov_y_deg = 50;
  return s;
}

struct Environment {
  std::unique_ptr<gl::Context> context = gl::create_headless_context();
  runtime::ResidentScene scene, scene_f32;
  std::unique_ptr<render::Renderer> compute, fragment, compute_f32;
  image::Image reference;  // wavelet-lookup, every band
  Environment() {
    testing::AnalyticSceneOptions o;
    o.level = env_int("TRILLIUM_BENCH_LEVEL", 3);
    o.table_level = o.level;
    o.k = size_t(env_int("TRILLIUM_BENCH_K", 64));
    scene = testing::analytic_resident_scene(o);
    o.v_encoding = format::Encoding::kFloat32;
    scene_f32 = testing::analytic_resident_scene(o);
    compute = std::make_unique<render::Renderer>(scene);
    compute_f32 = std::make_unique<render::Renderer>(scene_f32);
    compute_f32->finish_uploads();
    render::RendererOptions f;
    f.compute = false;
    fragment = std::make_unique<render::Renderer>(scene, f);
    compute->finish_uploads();
    fragment->finish_uploads();
    runtime::ShadingOptions ref;
    ref.mode = runtime::ShadingMode::kWaveletLookup;
    compute->render(ref, bench_spec());
    reference = compute->read_linear();
    compute->wait_times();
    std::fprintf(stderr, "render bench: %s, level %d, k %zu, %d x %d\n",
                 context->info().summary().c_str(), o.level, o.k, bench_spec().width,
                 bench_spec().height);
  }
};

Environment& environment() {
  static Environment e;
  return e;
}

double relative_l2(const image::Image& a, const image::Image& ref) {
  double num = 0, den = 0;
  for (size_t i = 0; i < ref.pixel_count(); ++i) {
    if (ref.data[4 * i + 3] <= 0.0f) continue;
    for (int c = 0; c < 3; ++c) {
      const double d = a.data[4 * i + size_t(c)] - ref.data[4 * i + size_t(c)];
      num += d * d;
      den += double(ref.data[4 * i + size_t(c)]) * ref.data[4 * i + size_t(c)];
    }
  }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

// variant: 0 compute pass, 1 fragment pass, 2 compute pass with V stored float32 (not snorm16).
void frame(benchmark::State& state, runtime::ShadingOptions o, int variant) {
  Environment& e = environment();
  render::Renderer& r = variant == 0 ? *e.compute : variant == 1 ? *e.fragment : *e.compute_f32;
  const runtime::ImageSpec spec = bench_spec();
  r.render(o, spec);  // warm-up: compiles the program
  r.wait_times();
  const double error = relative_l2(r.read_linear(), e.reference);
  double ids = 0, shade = 0, total = 0;
  for (auto _ : state) {
    r.render(o, spec);
    const std::optional<render::FrameTimes> t = r.wait_times();
    const double ms = t ? t->total_ms() : 0.0;
    state.SetIterationTime(ms / 1e3);
    ids += t ? t->ids_ms : 0.0;
    shade += t ? t->shade_ms : 0.0;
    total += ms;
  }
  const double n = double(state.iterations());
  state.counters["gpu_ms"] = total / n;
  state.counters["ids_ms"] = ids / n;
  state.counters["shade_ms"] = shade / n;
  state.counters["fps"] = total > 0 ? 1000.0 * n / total : 0.0;
  state.counters["rel_l2_vs_lookup"] = error;
  uint64_t v_bytes = 0;
  for (const runtime::PartMemory& p : r.gpu_memory().parts) {
    if (p.part.rfind("visibility/", 0) == 0) v_bytes += p.gpu_bytes;
  }
  state.counters["V_KiB"] = double(v_bytes) / 1024.0;
}

void register_all() {
  using runtime::ShadingMode;
  struct Case {
    const char* name;
    ShadingMode mode;
    int paper_level, bands, cap;
    int variant;
  };
  const Case cases[] = {
      {"paper_level1_80coeff", ShadingMode::kPaper, 1, 8, 0, 0},
      {"paper_level2_320coeff", ShadingMode::kPaper, 2, 8, 0, 0},
      {"wavelet_lookup", ShadingMode::kWaveletLookup, 1, 8, 0, 0},
      {"wavelet_lookup_fragment_pass", ShadingMode::kWaveletLookup, 1, 8, 0, 1},
      {"wavelet_lookup_V_float32", ShadingMode::kWaveletLookup, 1, 8, 0, 2},
      {"wavelet_lookup_band0", ShadingMode::kWaveletLookup, 1, 1, 0, 0},
      {"wavelet_lookup_cap16", ShadingMode::kWaveletLookup, 1, 8, 16, 0},
      {"wavelet_table", ShadingMode::kWaveletTable, 1, 8, 0, 0},
  };
  for (const Case& c : cases) {
    runtime::ShadingOptions o;
    o.mode = c.mode;
    o.paper_level = c.paper_level;
    o.band_limit = c.bands;
    o.node_cap = c.cap;
    benchmark::RegisterBenchmark(c.name, frame, o, c.variant)
        ->UseManualTime()
        ->Iterations(env_int("TRILLIUM_BENCH_FRAMES", 2))
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace trillium

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  trillium::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
