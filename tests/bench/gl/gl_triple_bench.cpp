// GLSL triple products on the GL device found (headless EGL: llvmpipe without a GPU), level 5,
// k = 32, 80, 128, 256 kept nodes per function, quality printed beside speed.
//
// Scene, in a local frame with +Z the normal: L a sky (1 + 0.5 y, tinted) plus a 0.5 deg sun of
// 1e4 times the sky; V the upper hemisphere minus random box occluders, 64 variants (one per
// "texel"); rho a normalised Phong lobe (n = 64) times cos theta. V and rho are truncated to
// their k largest nodes and stored as GPU sparse sets (float32 or the archive's snorm16, in 3
// bands {0,2,4,5} as streamed, or merged into one by gpu::merge_bands); 2048 products per dispatch,
// invocation i using V variant i % 64.
//
// Forms: lookup (the lighting's means from a mean pyramid buffer, exact), lookup_octahedral
// (the per-pixel lookup strategy: means from a 256^2 prefiltered equal-area octahedral map at
// each child's centre and solid angle, trilinear), dense_light (the lighting as a dense
// coefficient vector).
//
// Counters: ns_per_product (GPU time from GL_TIME_ELAPSED / products on a GPU; on a software
// renderer, whose timer queries do not measure compute work, the wall clock to glFinish;
// wall_ns_per_product and timer_ns_per_product give both), rel_err (mean over the
// 64 variants of |B - B_exact| / B_exact, luminance, B_exact by brute force over the leaves of
// the untruncated functions), set_bytes_per_item (GPU bytes of V per item). The start-up lines
// print the device and the GPU memory of the basis tables at levels 1..7.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"
#include "format/basis/sparse_wavelets.h"
#include "format/conventions/octahedral_map.h"
#include "runtime/gl/context.h"
#include "runtime/gl/gpu_timer.h"
#include "runtime/gl/program.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/gpu/environment_texture.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/lighting/octahedral_sampler.h"
#include "tests/support/triple_product.h"

namespace trillium::gl::bench {
std::span<const ShaderFile> bench_shader_files();
}

namespace {

using namespace trillium;

constexpr double kPi = 3.14159265358979323846;
constexpr int kLevel = 5;
constexpr int kVariants = 64;
constexpr uint32_t kProducts = 2048;
const glm::dvec3 kTint(1.0, 0.9, 0.8);

double sky_sun(const glm::dvec3& d) {
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.4, 0.3, 0.8));
  return 1.0 + 0.5 * d.y + (glm::dot(d, sun) > std::cos(0.5 * kPi / 180.0) ? 1e4 : 0.0);
}
double phong_lobe(const glm::dvec3& d) {
  if (d.z <= 0) return 0.0;
  const glm::dvec3 r = glm::normalize(glm::dvec3(0.3, 0.2, 0.9));
  return (64 + 2) / (2 * kPi) * std::pow(std::max(0.0, glm::dot(d, r)), 64) * d.z;
}
struct Box {
  glm::dvec3 lo, hi;
};
double visibility(const glm::dvec3& d, const std::vector<Box>& boxes) {
  if (d.z <= 0) return 0.0;
  for (const Box& b : boxes) {
    if (d.x > b.lo.x && d.x < b.hi.x && d.y > b.lo.y && d.y < b.hi.y && d.z > b.lo.z &&
        d.z < b.hi.z) {
      return 0.0;
    }
  }
  return 1.0;
}

struct Scene {
  const basis::HaarBasis* b = nullptr;
  std::vector<double> lm, rm;           // leaf means
  std::vector<std::vector<double>> vm;  // per variant
  std::vector<double> lc, rc;           // dense coefficients
  std::vector<std::vector<double>> vc;
  std::vector<double> exact;              // per variant (luminance = sky scalar x tint mean)
  std::vector<glm::vec4> pyramid, dense;  // lighting buffers (RGB)
  std::vector<uint16_t> env_halves;       // 256^2 octahedral chain
  int env_size = 256, env_levels = 9;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene s;
    s.b = &basis::HaarBasis::at_level(kLevel);
    const auto& t = s.b->tree();
    s.lm = basis::project_leaf_means(t, sky_sun, 16);
    s.rm = basis::project_leaf_means(t, phong_lobe, 8);
    s.lc = s.b->analyse_means(s.lm);
    s.rc = s.b->analyse_means(s.rm);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1), z(0, 1);
    for (int v = 0; v < kVariants; ++v) {
      std::vector<Box> boxes;
      for (int k = 0; k < 3; ++k) {
        const glm::dvec3 c(u(rng), u(rng), z(rng)), h(0.1 + 0.3 * z(rng), 0.1 + 0.3 * z(rng), 0.3);
        boxes.push_back({c - h, c + h});
      }
      s.vm.push_back(basis::project_leaf_means(
          t, [&](const glm::dvec3& d) { return visibility(d, boxes); }, 4));
      s.vc.push_back(s.b->analyse_means(s.vm.back()));
      s.exact.push_back(runtime::triple_brute_force<double, double>(t, s.lm, s.vm.back(), s.rm));
    }
    const auto pyr = s.b->mean_pyramid(s.lm);
    for (double m : pyr) s.pyramid.emplace_back(glm::vec3(kTint * m), 0.0f);
    for (double c : s.lc) s.dense.emplace_back(glm::vec3(kTint * c), 0.0f);
    // Octahedral base texels: 4 x 4 samples per texel (the sun covers a fraction of a texel).
    const int n = s.env_size;
    std::vector<glm::vec3> base(size_t(n) * n);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        double sum = 0;
        for (int b = 0; b < 4; ++b)
          for (int a = 0; a < 4; ++a)
            sum += sky_sun(conventions::octahedral_direction(
                glm::dvec2((i + (a + 0.5) / 4) / n, (j + (b + 0.5) / 4) / n)));
        base[size_t(j) * n + i] = glm::vec3(kTint * (sum / 16));
      }
    }
    const auto chain = lighting::OctahedralMipChain::from_base(n, base);
    s.env_levels = chain.levels();
    for (int m = 0; m < chain.levels(); ++m) {
      for (const glm::vec3& x : chain.level(m)) {
        for (int c = 0; c < 3; ++c) s.env_halves.push_back(glm::packHalf1x16(x[c]));
      }
    }
    return s;
  }();
  return s;
}

enum Form { kLookup = 0, kLookupOctahedral = 1, kDenseLight = 2 };
const char* kFormNames[] = {"lookup", "lookup_octahedral", "dense_light"};

struct Gpu {
  std::unique_ptr<gl::Context> context;
  gl::ShaderLibrary lib;
  std::unique_ptr<gpu::GpuBasisTables> tables;
  gl::Buffer pyramid, dense, results;
  gl::Texture2D env;
  std::map<std::string, gl::Program> programs;

  static Gpu& get() {
    static Gpu* g = [] {
      auto* g = new Gpu;
      g->context = gl::create_headless_context();
      g->lib = gl::ShaderLibrary::builtin();
      g->lib.add(gl::bench::bench_shader_files());
      const Scene& s = scene();
      g->tables = std::make_unique<gpu::GpuBasisTables>(gpu::build_basis_tables(*s.b));
      g->pyramid = gl::Buffer::from(std::span<const glm::vec4>(s.pyramid));
      g->dense = gl::Buffer::from(std::span<const glm::vec4>(s.dense));
      g->results = gl::Buffer(kProducts * sizeof(glm::vec4), 0);
      g->env = gpu::upload_octahedral_environment(s.env_size, s.env_levels, s.env_halves);
      return g;
    }();
    return *g;
  }

  const gl::Program& program(Form form, int bands) {
    const std::string key = std::to_string(form) + "/" + std::to_string(bands);
    auto it = programs.find(key);
    if (it != programs.end()) return it->second;
    std::vector<gl::Define> d = {{"TRILLIUM_SPARSE_BANDS", std::to_string(bands)}};
    if (form == kDenseLight) {
      d.push_back({"TRILLIUM_TRIPLE_DENSE_LIGHT", ""});
    } else {
      d.push_back({"TRILLIUM_TRIPLE_LOOKUP", ""});
      d.push_back({form == kLookup ? "BENCH_LIGHT_PYRAMID" : "BENCH_LIGHT_OCTAHEDRAL", ""});
    }
    return programs.emplace(key, gl::Program::compute(lib, "triple_bench.comp.glsl", d))
        .first->second;
  }
};

void BM_GlTriple(benchmark::State& st) {
  const Form form = static_cast<Form>(st.range(0));
  const size_t k = size_t(st.range(1));
  const auto encoding = static_cast<format::Encoding>(st.range(2));
  const int bands = int(st.range(3));
  const Scene& s = scene();
  Gpu& g = Gpu::get();
  // The archive's 3 bands as streamed, or the same set merged into one band (merge_bands).
  const std::vector<int> edges = {0, 2, 4, kLevel};
  std::vector<basis::SparseWaveletsF> vs;
  for (int v = 0; v < kVariants; ++v) {
    vs.push_back(basis::convert<float>(basis::keep_largest(*s.b, s.vc[size_t(v)], k)));
  }
  const std::vector<basis::SparseWaveletsF> rs = {
      basis::convert<float>(basis::keep_largest(*s.b, s.rc, k))};
  auto v_layout =
      gpu::layout_coefficient_set(format::encode_set(kLevel, vs, encoding, edges, false));
  auto r_layout =
      gpu::layout_coefficient_set(format::encode_set(kLevel, rs, encoding, edges, false));
  if (bands == 1) {
    v_layout = gpu::merge_bands(v_layout);
    r_layout = gpu::merge_bands(r_layout);
  }
  const gpu::GpuSparseSet v_set(v_layout), r_set(r_layout);
  const gl::Program& p = g.program(form, bands);
  g.tables->bind();
  v_set.bind(TRILLIUM_SET_V);
  r_set.bind(TRILLIUM_SET_RHO);
  (form == kDenseLight ? g.dense : g.pyramid).bind_storage(TRILLIUM_BINDING_FIRST_FREE);
  g.results.bind_storage(TRILLIUM_BINDING_FIRST_FREE + 1);
  g.env.bind(TRILLIUM_UNIT_ENVIRONMENT);
  p.set("u_count", kProducts);
  p.set("u_v_items", uint32_t(kVariants));
  const uint32_t groups = (kProducts + 63) / 64;
  p.dispatch(groups);  // warm-up: llvmpipe compiles the program's machine code here
  glFinish();
  // GPU time from GL_TIME_ELAPSED; a software renderer (llvmpipe) runs a dispatch on the CPU
  // and its timer queries do not measure it (they report 0 or a few microseconds), so there
  // the time is the wall clock to glFinish.
  const bool software = g.context->info().software;
  gl::GpuTimer timer(2);
  double gpu_total = 0, wall_total = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    timer.begin();
    p.dispatch(groups);
    timer.end();
    glFinish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double gpu = *timer.wait() * 1e-3;
    gpu_total += gpu;
    wall_total += wall;
    st.SetIterationTime(software ? wall : gpu);
  }
  st.counters["wall_ns_per_product"] =
      wall_total * 1e9 / (double(kProducts) * double(st.iterations()));
  st.counters["timer_ns_per_product"] =
      gpu_total * 1e9 / (double(kProducts) * double(st.iterations()));
  const auto out = g.results.read_all<glm::vec4>();
  double err = 0;
  for (int v = 0; v < kVariants; ++v) {
    const glm::vec3 b(out[size_t(v)]);
    const double lum = (b.x + b.y + b.z) / (kTint.x + kTint.y + kTint.z);
    err += std::fabs(lum - s.exact[size_t(v)]) / s.exact[size_t(v)];
  }
  st.counters["ns_per_product"] =
      (software ? wall_total : gpu_total) * 1e9 / (double(kProducts) * double(st.iterations()));
  st.counters["rel_err"] = err / kVariants;
  st.counters["k"] = double(k);
  st.counters["set_bytes_per_item"] = double(v_layout.bytes()) / kVariants;
  st.SetLabel(std::string(kFormNames[form]) +
              (encoding == format::Encoding::kSnorm16 ? " snorm16" : " float32") +
              (bands == 1 ? " merged" : " 3 bands"));
}

void args(benchmark::internal::Benchmark* b) {
  for (int form : {kLookup, kLookupOctahedral, kDenseLight}) {
    for (int enc : {int(format::Encoding::kFloat32), int(format::Encoding::kSnorm16)}) {
      for (int k : {32, 80, 128, 256}) b->Args({form, k, enc, 3});
    }
    b->Args({form, 128, int(format::Encoding::kFloat32), 1});
  }
}
BENCHMARK(BM_GlTriple)
    ->Apply(args)
    ->ArgNames({"form", "k", "enc", "bands"})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Gpu& g = Gpu::get();
  std::printf("GL device: %s\n", g.context->info().summary().c_str());
  for (int level = 1; level <= 7; ++level) {
    const auto& b = basis::HaarBasis::at_level(level);
    const gpu::GpuBasisTables t(gpu::build_basis_tables(b));
    std::printf(
        "basis tables, level %d: %u wavelets, %zu bytes on the GPU (nodes %zu, lookup %zu, "
        "roots %zu)\n",
        level, b.wavelet_count(), t.bytes(), t.node_bytes(), t.lookup_bytes(), t.root_bytes());
  }
  std::fflush(stdout);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
