// trillium sweep SCENE -o DIR: the measured speed/accuracy trade (pipeline/sweep/runner.h). Bakes
// and renders the scene over a grid of settings with the sibling tools, measures every setting
// and the baselines against the converged reference, and writes results.{csv,md,json} and the
// plots error-vs-frame-time / error-vs-size (.svg, .png) into DIR.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "pipeline/sweep/runner.h"

namespace trillium::cli {
namespace {

struct SweepArgs {
  std::string scene, output, grid, size, score_on = "covered";
  bool quick = false, json = false, quiet = false;
  int reference_spp = 0, reference_max_spp = 0, gl_frames = 5, cpu_frames = 3, threads = 0;
  double reference_margin = 6.0;
};

void run(const SweepArgs& a) {
  sweep::SweepOptions o;
  o.scene = a.scene;
  o.out_dir = a.output;
  if (!a.grid.empty()) o.grid_file = a.grid;
  if (a.quick && !a.grid.empty())
    throw std::invalid_argument("--quick and --grid exclude each other");
  o.quick = a.quick;
  o.reference_spp = a.reference_spp;
  o.reference_margin_db = a.reference_margin;
  o.reference_max_spp = a.reference_max_spp;
  o.gl_frames = a.gl_frames;
  o.cpu_frames = a.cpu_frames;
  o.threads = a.threads;
  o.score_meshes = a.score_on == "meshes";
  if (!a.size.empty()) {
    const size_t x = a.size.find_first_of("xX");
    try {
      size_t ew = 0, eh = 0;
      if (x == std::string::npos) throw std::invalid_argument("no x");
      o.width = std::stoi(a.size.substr(0, x), &ew);
      o.height = std::stoi(a.size.substr(x + 1), &eh);
      if (ew != x || eh != a.size.size() - x - 1 || o.width <= 0 || o.height <= 0)
        throw std::invalid_argument("bad");
    } catch (const std::exception&) {
      throw std::invalid_argument("--size: expected WIDTHxHEIGHT with positive integers, got '" +
                                  a.size + "'");
    }
  }
  if (!a.quiet) o.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const sweep::SweepResult r = sweep::run_sweep(o);
  if (a.json) std::printf("%s\n", r.report.dump(2).c_str());
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Measure the speed/accuracy trade: bake and render a scene over a grid of settings, with "
      "SH PRT, unshadowed IBL and equal-time Monte Carlo baselines");
  cmd->footer(
      R"(Per setting (one bake, one light archive, one player mode): relative MSE, PSNR (linear and
sRGB) and SSIM against the converged reference, bake time, archive size per part, light archive
size, GL frame time (median GPU ms, trillium-player --headless) and CPU frame time
(trillium-player --headless --cpu). Identical bakes and lights are made once (DIR/cache); the
reference is rendered once per scene, size and spp (DIR/reference.exr, reused while
DIR/reference.key matches). Baselines, one row each: SH PRT (orders 3-8, per-pixel diffuse transfer,
CPU dot product), image-based lighting without shadows, Monte Carlo at the default setting's frame
time.

Outputs in DIR: results.csv (every column, units in the names), results.md, results.json,
error-vs-frame-time.{svg,png}, error-vs-size.{svg,png} (log axes, Pareto front, the paper's
configuration highlighted), renders/, logs/.

Grids: the built-in default (16 settings: level, dense/sparse, coeffs/error, encoding, rotation
grid, nearest/interpolate, paper/wavelet-lookup/wavelet-table, atlas, subdivision); --quick (5
settings, 96x96, levels <= 2, 64-texel atlas); or --grid FILE (JSON, see pipeline/sweep/README.md).
Full sweep of the default sample (about 25 minutes on 2 busy cores with llvmpipe):
  samples/assets.sh && build/bin/trillium sweep samples/scenes/bunny-forest.json -o sweep-bunny \
      --size 128x128 --gl-frames 3 --cpu-frames 2)");
  cmd->add_option("scene", a->scene, "Scene file (.json, .gltf, .glb)")->required();
  cmd->add_option("-o,--output", a->output, "Output folder (created; caches are reused)")
      ->required();
  cmd->add_option("--grid", a->grid, "Grid file (JSON) instead of the built-in default grid");
  cmd->add_flag("--quick", a->quick, "The small built-in grid (5 settings, 96x96 unless --size)");
  cmd->add_option("--reference-spp", a->reference_spp,
                  "Fixed samples per pixel of the converged reference (0: render it until its "
                  "own noise is --reference-margin dB under the best setting)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--reference-margin", a->reference_margin,
                  "dB by which the reference's own noise must be under the best setting's error")
      ->check(CLI::Range(0.0, 40.0))
      ->capture_default_str();
  cmd->add_option("--reference-max-spp", a->reference_max_spp,
                  "The most spp the noise-driven reference may take (0: 65536, --quick 8192)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--size", a->size,
                  "Image size WIDTHxHEIGHT (default: the scene's; --quick 96x96)");
  cmd->add_option("--gl-frames", a->gl_frames, "Frames per GL timing (the first is left out)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  cmd->add_option("--cpu-frames", a->cpu_frames, "Frames per CPU timing (the first is left out)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads for bake, light, reference, SH (0: all)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--score-on", a->score_on,
                  "Which pixels the errors are over: covered (every pixel that sees geometry) or "
                  "meshes (the meshes' interior alone: the ground left out, 2 px from the edges; "
                  "what a material's settings change)")
      ->check(CLI::IsMember({"covered", "meshes"}))
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "Print results.json on stdout");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress lines");
  cmd->callback([a] { run(*a); });
}

}  // namespace trillium::cli
