// `trillium sweep`: bakes and renders a scene over a grid of settings (grid.h) with the sibling
// tools, measures each against the converged Monte Carlo reference, adds the baselines (SH PRT
// orders, unshadowed IBL, equal-time Monte Carlo) and writes the results (tables.h, plot.h).
//
// DIR layout:
//   reference.exr/.png/.json/.key   the converged reference; reused when .key matches (scene
//                                   file bytes and path, size, spp, seed)
//   cache/bake-<key>.glb/.json      one bake per distinct set of bake flags (key: FNV-1a 64 of
//   cache/light-<key>.glb/.json     the scene key and the flags); .json is the tool's report plus
//                                   the measured wall time, written last, so a bake interrupted
//                                   before it is redone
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
  int reference_spp = 0;            // 0: 1024 (--quick: 256)
  int width = 0, height = 0;        // 0: the scene's (--quick: 96 x 96)
  int gl_frames = 5;                // frames per GL timing (the first is left out of the median)
  int cpu_frames = 3;               // frames per CPU timing
  int threads = 0;                  // for bake, light, reference and the SH baseline (0: all)
  std::filesystem::path tools_dir;  // empty: next to /proc/self/exe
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
