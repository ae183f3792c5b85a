// GL renderer vs CPU evaluator, every mode, on the analytic sphere-on-ground scene (two
// visibility textures, gutters, per-texel and constant weights, a view-sliced lobe, a normal
// map, a hopf-icosa and an euler-zyz table, a prefiltered map), 64 x 48 pixels, level 3.
//
// Metric (per pixel, per channel, on linear RGBA): the pixels compared are those where the GL
// and CPU id passes name the same triangle (or both the background) at every one of the pixel's
// N x N samples; there |gl - cpu| <= 1e-3 max(|cpu|, 0.01 m), m the channel's mean |cpu| over the
// compared pixels (a floor so that near-black pixels are held to 1e-5 m instead of a
// meaningless relative error); coverage (A) must match exactly. At least 90% of the pixels must
// be compared. The tests print the largest relative error per mode.
//
// The metric is shown to catch real bugs: two shaders with a deliberate, subtle defect (the
// triple product's T_lmn terms dropped; the paper mode's leaf areas swapped pairwise) layered
// over the built-in ones must fail it, and so must a 0.2% intensity error.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>

#include <gtest/gtest.h>

#include "runtime/cpu/evaluator.h"
#include "runtime/render/render_shaders.h"
#include "runtime/render/renderer.h"
#include "tests/runtime/gl/gl_test_context.h"
#include "tests/runtime/scene/analytic_scene.h"

namespace trillium::render {
namespace {

using runtime::ShadingMode;
using runtime::ShadingOptions;

struct Agreement {
  bool ok = true;
  double worst = 0.0;     // largest |gl - cpu| / max(|cpu|, floor)
  double compared = 0.0;  // fraction of pixels compared
  int failures = 0;
  std::string first_failure;
};

Agreement compare(const image::Image& gl, const cpu::IdBuffer& gl_ids, const image::Image& cpu,
                  const cpu::IdBuffer& cpu_ids, int n) {
  Agreement a;
  const int w = cpu.width, h = cpu.height;
  std::vector<bool> use(size_t(w) * h, true);
  int count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int b = 0; b < n; ++b) {
        for (int c = 0; c < n; ++c) {
          if (gl_ids.at(x * n + c, y * n + b) != cpu_ids.at(x * n + c, y * n + b))
            use[size_t(y) * w + x] = false;
        }
      }
      count += use[size_t(y) * w + x];
    }
  }
  a.compared = double(count) / double(w * h);
  double mean[3] = {0, 0, 0};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (use[size_t(y) * w + x])
        for (int c = 0; c < 3; ++c) mean[c] += std::fabs(cpu.at(x, y, c)) / std::max(count, 1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!use[size_t(y) * w + x]) continue;
      for (int c = 0; c < 4; ++c) {
        const double g = gl.at(x, y, c), r = cpu.at(x, y, c);
        const double floor = c < 3 ? 0.01 * mean[c] : 1.0;
        const double rel = std::fabs(g - r) / std::max(std::fabs(r), floor);
        const bool bad = c == 3 ? g != r : rel > 1e-3 || !std::isfinite(g);
        a.worst = std::max(a.worst, c < 3 ? rel : 0.0);
        if (bad) {
          if (a.failures++ == 0) {
            a.first_failure = "pixel " + std::to_string(x) + "," + std::to_string(y) + " channel " +
                              std::to_string(c) + ": gl " + std::to_string(g) + " cpu " +
                              std::to_string(r);
          }
        }
      }
    }
  }
  a.ok = a.failures == 0 && a.compared >= 0.9;
  return a;
}

runtime::ImageSpec spec(int ssaa = 1) {
  runtime::ImageSpec s;
  s.width = 64;
  s.height = 48;
  s.ssaa = ssaa;
  s.camera.position = {1.5, 1.15, 2.1};
  s.camera.target = {0.0, 0.35, 0.0};
  s.camera.fov_y_deg = 50;
  return s;
}

class Parity : public gl::testing::GlTest {
 protected:
  static runtime::ResidentScene& cpu_scene() {
    static runtime::ResidentScene s = testing::analytic_resident_scene();
    return s;
  }
  static const runtime::ResidentScene& gl_scene() {
    static const runtime::ResidentScene s = testing::analytic_resident_scene({}, 1);
    return s;
  }
  static cpu::CpuEvaluator& evaluator() {
    static cpu::CpuEvaluator e(cpu_scene());
    return e;
  }

  Agreement run(Renderer& r, const ShadingOptions& o, const runtime::ImageSpec& s,
                const ShadingOptions* cpu_options = nullptr) {
    const auto t0 = std::chrono::steady_clock::now();
    r.render(o, s);
    const image::Image gl = r.read_linear();
    std::printf("[time] gl %.2f s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const cpu::IdBuffer gl_ids = r.read_ids();
    cpu::IdBuffer cpu_ids;
    const image::Image cpu = evaluator().render(cpu_options ? *cpu_options : o, s, &cpu_ids);
    return compare(gl, gl_ids, cpu, cpu_ids, s.ssaa);
  }

  void expect_parity(Renderer& r, const ShadingOptions& o, const runtime::ImageSpec& s,
                     const char* what) {
    const Agreement a = run(r, o, s);
    std::printf("[parity] %-44s worst relative %.2e, %5.1f%% of pixels compared\n", what, a.worst,
                100.0 * a.compared);
    EXPECT_TRUE(a.ok) << what << ": " << a.failures
                      << " values outside 1e-3 (first: " << a.first_failure << "), "
                      << 100.0 * a.compared << "% compared";
  }

  // The GL renderer with `from` replaced by `to` in render_triple.glsl must fail parity in `mode`.
  void expect_bug_caught(const char* what, const std::string& from, const std::string& to,
                         ShadingMode mode) {
    gl::ShaderLibrary lib = render_shader_library();
    std::string src = lib.source("render_triple.glsl");
    ASSERT_NE(src.find(from), std::string::npos) << what;
    src.replace(src.find(from), from.size(), to);
    lib.add("render_triple.glsl", src);
    RendererOptions ro;
    ro.library = &lib;
    Renderer r(gl_scene(), ro);
    r.finish_uploads();
    ShadingOptions o;
    o.mode = mode;
    const Agreement a = run(r, o, spec());
    std::printf("[parity] deliberate bug (%s): worst relative %.2e\n", what, a.worst);
    EXPECT_FALSE(a.ok) << what;
  }
};

TEST_F(Parity, EveryModeMatchesTheCpuEvaluator) {
  Renderer r(gl_scene());
  r.finish_uploads();
  ASSERT_TRUE(r.streaming_done());
  ShadingOptions o;
  o.env_rotation_deg = 35;
  o.intensity = 1.3;
  o.mode = ShadingMode::kWaveletLookup;
  expect_parity(r, o, spec(), "wavelet-lookup");
  o.mode = ShadingMode::kWaveletTable;
  expect_parity(r, o, spec(), "wavelet-table (hopf, interpolate)");
  o.table_lookup = runtime::TableLookup::kNearest;
  expect_parity(r, o, spec(), "wavelet-table (hopf, nearest)");
  // Light 1: the paper's euler-zyz grid, no prefiltered map (black background).
  o.light = 1;
  o.mode = ShadingMode::kPaper;
  o.paper_level = 1;
  expect_parity(r, o, spec(), "paper level 1 (euler, nearest)");
  o.paper_level = 2;
  o.table_lookup = runtime::TableLookup::kInterpolate;
  expect_parity(r, o, spec(), "paper level 2 (euler, interpolate)");
}

// The view-sliced lobe named as a GGX metal lobe: both wavelet modes shade it in the glossy
// occlusion form (render_glossy.glsl against runtime/cpu/glossy.cpp), lookup with the sources'
// exact lobe at their leaves.
TEST_F(Parity, GlossyOcclusionFormMatchesToo) {
  testing::AnalyticSceneOptions ao;
  ao.glossy_kind = "mr-metal-base";
  const runtime::ResidentScene gl = testing::analytic_resident_scene(ao, 1);
  runtime::ResidentScene cpu = testing::analytic_resident_scene(ao);
  cpu::CpuEvaluator ev(cpu);
  Renderer r(gl);
  r.finish_uploads();
  ASSERT_TRUE(r.streaming_done());
  // The fragment pass reads the next samples' ids for the footprint from its own texture.
  RendererOptions fragment_options;
  fragment_options.compute = false;
  Renderer fragment(gl, fragment_options);
  fragment.finish_uploads();
  ShadingOptions o;
  o.env_rotation_deg = 35;
  o.intensity = 1.3;
  struct Case {
    ShadingMode mode;
    Renderer* renderer;
    const char* what;
  };
  const Case cases[] = {
      {ShadingMode::kWaveletLookup, &r, "glossy form, wavelet-lookup"},
      {ShadingMode::kWaveletTable, &r, "glossy form, wavelet-table"},
      {ShadingMode::kWaveletLookup, &fragment, "glossy form, lookup, fragment pass"}};
  for (const Case& c : cases) {
    o.mode = c.mode;
    c.renderer->render(o, spec());
    const image::Image gl_image = c.renderer->read_linear();
    const cpu::IdBuffer gl_ids = c.renderer->read_ids();
    cpu::IdBuffer cpu_ids;
    const image::Image cpu_image = ev.render(o, spec(), &cpu_ids);
    const Agreement a = compare(gl_image, gl_ids, cpu_image, cpu_ids, 1);
    const char* what = c.what;
    std::printf("[parity] %-44s worst relative %.2e, %5.1f%% of pixels compared\n", what, a.worst,
                100.0 * a.compared);
    EXPECT_TRUE(a.ok) << what << ": " << a.failures
                      << " values outside 1e-3 (first: " << a.first_failure << ")";
    // The form is in use: the same frame with the slices alone differs.
    ShadingOptions sliced = o;
    sliced.exact_lobes = false;
    const image::Image s = ev.render(sliced, spec());
    double diff = 0;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) diff += std::fabs(s.at(x, y, 0) - cpu_image.at(x, y, 0));
    EXPECT_GT(diff / (s.width * s.height), 1e-4) << what;
  }
}

TEST_F(Parity, BudgetsFiltersAndSupersampling) {
  Renderer r(gl_scene());
  r.finish_uploads();
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletLookup;
  o.env_rotation_deg = -60;
  o.texel_filter = runtime::TexelFilter::kNearest;
  o.node_cap = 10;
  o.normal_maps = false;
  expect_parity(r, o, spec(), "lookup, nearest texels, cap 10, no normal map");
  o.node_cap = 0;
  o.band_limit = 2;
  o.texel_filter = runtime::TexelFilter::kBilinear;
  expect_parity(r, o, spec(), "lookup, 2 bands");
  o.band_limit = 8;
  expect_parity(r, o, spec(2), "lookup, ssaa 2");
}

TEST_F(Parity, FragmentShadingPassMatchesToo) {
  RendererOptions ro;
  ro.compute = false;
  Renderer r(gl_scene(), ro);
  r.finish_uploads();
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletTable;
  o.env_rotation_deg = 10;
  expect_parity(r, o, spec(), "wavelet-table, fragment pass");
  // The lookup's remainder taps read their own texture unit, not the id texture's (the sphere's
  // samples tap it; the floor's read its shared light).
  o.mode = ShadingMode::kWaveletLookup;
  expect_parity(r, o, spec(), "wavelet-lookup, fragment pass");
}

// The band source holds the stream back until the test opens it, so the first frame is known
// to render with only the coarse band resident.
class GatedSource final : public runtime::BandSource {
 public:
  explicit GatedSource(std::shared_ptr<const runtime::BandSource> inner)
      : inner_(std::move(inner)) {}
  format::CoefficientBand band(size_t texture, int b) const override {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return open_; });
    return inner_->band(texture, b);
  }
  void open() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      open_ = true;
    }
    cv_.notify_all();
  }

 private:
  std::shared_ptr<const runtime::BandSource> inner_;
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  bool open_ = false;
};

TEST_F(Parity, FirstFrameRendersTheCoarseBandAndRefines) {
  runtime::ResidentScene scene = testing::analytic_resident_scene({}, 1);
  auto gate = std::make_shared<GatedSource>(scene.band_source);
  scene.band_source = gate;
  Renderer r(scene);
  ShadingOptions o;
  o.mode = ShadingMode::kWaveletLookup;
  ShadingOptions coarse = o;
  coarse.band_limit = 1;
  const Agreement first = run(r, o, spec(), &coarse);
  EXPECT_EQ(r.frame_bands(), 1);
  EXPECT_FALSE(r.streaming_done());
  EXPECT_TRUE(first.ok) << first.first_failure;
  gate->open();
  r.finish_uploads();
  EXPECT_EQ(r.resident_bands(), 3);
  const Agreement full = run(r, o, spec());
  EXPECT_EQ(r.frame_bands(), 3);
  EXPECT_TRUE(full.ok) << full.first_failure;
  EXPECT_GT(r.upload_stats().bytes, 0u);
}

TEST_F(Parity, TheMetricCatchesDeliberateBugs) {
  // A 0.2% intensity error.
  {
    Renderer r(gl_scene());
    r.finish_uploads();
    ShadingOptions o, cpu_o;
    o.intensity = 1.002;
    EXPECT_FALSE(run(r, o, spec(), &cpu_o).ok);
  }
  // The T_lmn terms dropped from the fused triple product.
  expect_bug_caught("no T_lmn", "if (gh == vec3(0.0)) continue;", "continue;",
                    ShadingMode::kWaveletLookup);
  // The paper mode's 1 / sqrt(area) of neighbouring leaves swapped.
  expect_bug_caught("paper areas swapped", "paper[inv_base + t]", "paper[inv_base + (t ^ 1u)]",
                    ShadingMode::kPaper);
}

}  // namespace
}  // namespace trillium::render
