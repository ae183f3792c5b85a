// `trillium sweep`: bakes and renders a scene over a grid of settings (grid.h) with the sibling
// tools, measures each against the converged Monte Carlo reference, adds the baselines (SH PRT
// orders, unshadowed IBL, equal-time Monte Carlo) and writes the results (tables.h, plot.h).
//
// DIR layout:
//   reference.exr/.png/.json/.key   the converged reference; reused when .key matches (scene
//                                   file bytes and path, size, seed, spp or "noise") and, for a
//                                   noise-driven one, its noise estimate meets the target
//   cache/bake-<key>.glb/.json      one bake per distinct set of bake flags (key: FNV-1a 64 of
//   cache/light-<key>.glb/.json     the scene key and the flags); .json is the tool's report plus
//                                   the measured wall time, written last, so a bake interrupted
//                                   before it is redone
//   cache/mesh-coverage.exr         with score_meshes: the meshes' coverage, and the mask made
//   cache/mesh-mask.exr             of it (the truth's noise is estimated over it too)
//   renders/<setting>.exr           the player's image of each setting, and each baseline's
//   logs/<setting>.log              the tools' stderr
//   results.csv/.md/.json, error-vs-frame-time.svg/.png, error-vs-size.svg/.png
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/sweep/grid.h"
#include "pipeline/sweep/tables.h"

namespace trillium::sweep {

struct SweepOptions {
  std::filesystem::path scene;
  std::filesystem::path out_dir;
  std::optional<std::filesystem::path> grid_file;
  bool quick = false;
  // The truth's noise. By default it is rendered until its own noise estimate (two independent
  // halves, trillium reference --target-psnr) is reference_margin_db under the best setting
  // measured: first to reference_start_db, then, after every setting is measured, again to
  // best + margin if it was not there (each row re-scored), up to reference_max_spp.
  // reference_spp > 0: a fixed spp instead, no noise estimate.
  int reference_spp = 0;
  double reference_margin_db = 6.0;
  double reference_start_db = 0.0;  // 0: 40 dB (--quick: 34)
  int reference_max_spp = 0;        // 0: 65536 (--quick: 8192)
  int width = 0, height = 0;        // 0: the scene's (--quick: 96 x 96)
  int gl_frames = 5;                // frames per GL timing (the first is left out of the median)
  int cpu_frames = 3;               // frames per CPU timing
  int threads = 0;                  // for bake, light, reference and the SH baseline (0: all)
  // Score the meshes' interior alone (mask.h; `trillium reference --no-ground` gives the
  // coverage) instead of every covered pixel.
  bool score_meshes = false;
  std::filesystem::path tools_dir;              // empty: next to /proc/self/exe
  std::function<void(const std::string&)> log;  // one progress line each call
};

struct SweepResult {
  std::vector<Row> rows;
  nlohmann::json report;  // what results.json holds
};

// Throws std::invalid_argument (bad input: scene, grid) or std::runtime_error (a tool failed,
// naming the setting, the command and its log).
SweepResult run_sweep(const SweepOptions& options);

}  // namespace trillium::sweep
