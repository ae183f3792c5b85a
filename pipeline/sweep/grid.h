// The settings a sweep measures: one Setting is one bake (trillium bake flags), one light archive
// (trillium light flags) and one way to render (trillium-player flags). A grid file lists them
// (JSON; pipeline/sweep/README.md documents the keys with an example):
//
//   {
//     "defaults": {"level": 3, "atlas_res": 128},          // optional, applied to every setting
//     "settings": [                                        // required, at least one
//       {"name": "paper-d1", "level": 1, "dense": 1, "mode": "paper", "paper": true},
//       {"name": "sparse-64", "coeffs": 64}
//     ],
//     "baselines": {"sh_orders": [3, 4, 5, 6, 7, 8], "sh_rays_per_side": 16,
//                   "ibl": true, "equal_time": true}       // optional
//   }
//
// Setting keys: name (string, unique; default "setting-<index>"), level (0..7), at most one of
// dense (0..7, <= level) / coeffs (>= 1) / error (0..1) (none: coeffs 128, the bake's default),
// encoding (snorm16 snorm8 float16 float32), atlas_res (8..16384), subdiv (0..8; absent: the
// scene's), views (2..64), rays_per_side (1..16), mode (paper wavelet-lookup wavelet-table),
// table_lookup (nearest interpolate), paper_level (1..2, <= level), grid (hopf euler), grid_dims
// (string, as trillium light --grid-dims), lookup_size (0 or a power of two), ssaa (1..8: the
// player's supersampling per side, for the image and both timings), paper (bool: the
// paper's configuration, highlighted), default (bool: the frame time the equal-time Monte Carlo
// baseline gets). Errors name the file and the JSON pointer of the offending value.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace trillium::sweep {

struct BakeSettings {
  int level = 3;
  std::string budget = "coeffs";  // dense, coeffs or error
  int dense = 1;
  int coeffs = 128;
  double error = 0.05;
  std::string encoding = "snorm16";
  int atlas_res = 256;
  std::optional<int> subdiv;
  int views = 8;
  int rays_per_side = 2;
  // trillium bake's flags for these settings (without scene, -o, --json).
  std::vector<std::string> args() const;
  std::string budget_label() const;  // "dense 1", "coeffs 64", "error 0.05"
};

struct LightSettings {
  std::string strategy = "lookup";  // from the mode: table for paper / wavelet-table
  int level = 3;                    // the bake's level (lookup) / the table's level (table)
  std::string grid = "hopf";
  std::string grid_dims;  // empty: the tool's default
  int lookup_size = 0;
  std::vector<std::string> args() const;
};

struct RenderSettings {
  std::string mode = "wavelet-lookup";
  std::string table_lookup = "interpolate";
  int paper_level = 1;
  int ssaa = 1;
  std::vector<std::string> args() const;
};

struct Setting {
  std::string name;
  BakeSettings bake;
  LightSettings light;
  RenderSettings render;
  bool paper = false;       // the paper's configuration
  bool is_default = false;  // the equal-time baseline's frame time
  // The light a setting needs, from its bake and render settings.
  void derive_light();
};

struct Baselines {
  std::vector<int> sh_orders{3, 4, 5, 6, 7, 8};
  int sh_rays_per_side = 16;
  bool ibl = true;
  bool equal_time = true;
};

struct Grid {
  std::vector<Setting> settings;
  Baselines baselines;
};

// Throws std::invalid_argument "<source>: <json pointer>: <problem>".
Grid parse_grid(const nlohmann::json& j, const std::string& source);
Grid load_grid(const std::filesystem::path& file);

// The built-in grids: the full default (18 settings over every axis) and --quick.
Grid default_grid();
Grid quick_grid();

}  // namespace trillium::sweep
