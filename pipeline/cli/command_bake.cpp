// trillium bake SCENE -o OBJECT.glb: the asset build step (pipeline/bake/object_bake.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "format/container/archive_io.h"
#include "format/scene/scene.h"
#include "pipeline/bake/bake_settings.h"
#include "pipeline/bake/object_bake.h"
#include "pipeline/bake/preset.h"
#include "pipeline/common/depfile.h"
#include "pipeline/common/progress.h"
#include "pipeline/lighting/environment_source.h"

namespace trillium::cli {
namespace {

struct BakeArgs {
  std::string scene, output, shard, encoding = "snorm16", bands, preset, horizon = "one", depfile;
  bool level_given = false, budget_given = false;
  int level = 5, rays_per_side = 2, atlas_res = 256, subdiv = -1, threads = 0, views = 0;
  int dense = -1;
  size_t coeffs = 128;
  double error = -1, atlas_density = 0, ground_extent = 4.0, brdf_error = 0.01;
  bool json = false, quiet = false, no_lossless = false;
};

void print_sizes(const format::ArchiveStats& stats) {
  fmt::print("{:<34} {:>12} {:>12}\n", "part", "raw bytes", "stored bytes");
  for (const auto& p : stats.parts)
    fmt::print("{:<34} {:>12} {:>12}\n", p.part, p.raw_bytes, p.stored_bytes);
  fmt::print("{:<34} {:>12} {:>12}\n", "file", "", stats.file_bytes);
}

nlohmann::json sizes_json(const format::ArchiveStats& stats) {
  nlohmann::json parts = nlohmann::json::array();
  for (const auto& p : stats.parts)
    parts.push_back(
        {{"part", p.part}, {"raw_bytes", p.raw_bytes}, {"stored_bytes", p.stored_bytes}});
  return {{"file_bytes", stats.file_bytes}, {"parts", parts}};
}

// The preset named, or the one the scene's environment asks for (pipeline/bake/preset.h).
// read_environment: set when the environment map was read to choose.
pipeline::Preset resolve_preset(const BakeArgs& a, const scene::Scene& scene, std::string* why,
                                bool* read_environment) {
  *read_environment = false;
  if (!a.preset.empty()) {
    *why = "preset " + a.preset + " (given)";
    return pipeline::parse_preset(a.preset);
  }
  // --level and a budget flag leave nothing for a preset to choose: no need to read the map.
  if (a.level_given && a.budget_given) {
    *why = "no preset: --level and the budget are given";
    return pipeline::Preset::kPaper;
  }
  std::vector<std::string> warnings;
  pipeline::EnvironmentLoadOptions lo;
  lo.warnings = &warnings;
  *read_environment = scene.environment.file.has_value();
  try {
    const pipeline::PresetChoice c =
        pipeline::choose_preset(pipeline::load_environment(scene.environment, lo));
    *why = c.reason;
    return c.preset;
  } catch (const std::exception& e) {
    *why = fmt::format("preset paper: the environment could not be read to choose ({})", e.what());
    return pipeline::Preset::kPaper;
  }
}

void run_bake(const BakeArgs& a) {
  pipeline::BakeSettings s;
  const scene::Scene scene = scene::load_scene(a.scene);
  std::string preset_reason;
  bool read_environment = false;
  const pipeline::Preset preset = resolve_preset(a, scene, &preset_reason, &read_environment);
  // Presets (README.md, "Choosing settings"): explicit --level and budget flags override them.
  //   paper          level 1, dense (the paper's 80 coefficients): on the default sample's
  //                  speed/accuracy front (trillium sweep), the most accurate per ms and per MB
  //   all-frequency  level 4, 64 kept wavelet nodes per texel: sharp shadows of small lights
  // The all-frequency preset slices glossy lobes over 32 x 32 views: where V occludes, the
  // runtime's occlusion form still blends slices, and 8 x 8 (25 degrees apart) smears a
  // roughness-0.3 lobe across the ground's horizon (bunny-metal-forest's mesh: 29.8 dB at 8,
  // 32.2 at 16, 32.4 at 32). A glossy floor reflecting an occluder needs the 32: the metal floor
  // in front of the bunny under sunset.exr, 32.83 dB at 16 and 41.05 dB at 32, for 1.5 % more
  // archive (docs/glossy.md). A lobe sharper than that grid gets a finer one, up to 64, from its
  // width (BakeSettings::views_for: 56 at roughness 0.3); --views n puts every lobe at n.
  int preset_level = 1, preset_dense = 1, preset_views = 8, preset_sharp_views = 0;
  size_t preset_coeffs = 0;
  if (preset == pipeline::Preset::kAllFrequency) {
    preset_level = 4;
    preset_dense = -1;
    preset_coeffs = 64;
    preset_views = 32;
    preset_sharp_views = int(pipeline::kMaxViewsPerSide);
  }
  s.level = a.level_given ? a.level : preset_level;
  s.rays_per_side = a.rays_per_side;
  if (a.horizon == "zero") {
    s.visibility_fill = pipeline::VisibilityFill::kZero;
  } else if (a.horizon != "one") {
    throw std::invalid_argument("--below-horizon: '" + a.horizon + "' is not one or zero");
  }
  if (!a.budget_given && preset_dense >= 0) {
    s.visibility = {pipeline::Budget::Kind::kDense, 0, 0, preset_dense};
  } else if (!a.budget_given) {
    s.visibility = {pipeline::Budget::Kind::kKeep, preset_coeffs, 0, 1};
  } else if (a.dense >= 0) {
    s.visibility = {pipeline::Budget::Kind::kDense, 0, 0, a.dense};
  } else if (a.error >= 0) {
    s.visibility = {pipeline::Budget::Kind::kError, 0, a.error, 1};
  } else {
    s.visibility = {pipeline::Budget::Kind::kKeep, a.coeffs, 0, 1};
  }
  s.brdf_error = a.brdf_error;
  if (a.views == 1) {
    throw std::invalid_argument(
        fmt::format("--views: 1 is not 0 (the preset's) or 2..{}", pipeline::kMaxViewsPerSide));
  }
  s.view_resolution = static_cast<uint32_t>(a.views == 0 ? preset_views : a.views);
  s.sharp_view_resolution = static_cast<uint32_t>(a.views == 0 ? preset_sharp_views : 0);
  if (!format::parse_encoding(a.encoding, &s.encoding)) {
    throw std::invalid_argument("--encoding: '" + a.encoding +
                                "' is not snorm16, snorm8, float16 or float32");
  }
  if (!a.bands.empty()) {
    for (const std::string& e : CLI::detail::split(a.bands, ','))
      s.band_edges.push_back(std::stoi(e));
  }
  s.atlas.resolution = a.atlas_res;
  s.atlas.texels_per_metre = a.atlas_density;
  s.atlas.ground_extent = a.ground_extent;
  s.atlas.threads = a.threads;
  s.subdivision = a.subdiv;
  s.threads = a.threads;
  if (!a.shard.empty()) {
    if (std::sscanf(a.shard.c_str(), "%d/%d", &s.shard_index, &s.shard_count) != 2) {
      throw std::invalid_argument("--shard: expected I/N, got '" + a.shard + "'");
    }
  }
  if (a.quiet) pipeline::Progress::set_default_mode(pipeline::Progress::Mode::kNever);
  if (!a.quiet && !a.json) fmt::print(stderr, "trillium bake: {}\n", preset_reason);
  pipeline::BakeReport rep;
  const format::ObjectArchive archive = pipeline::bake_object(scene, s, &rep);
  format::WriteOptions wo;
  wo.lossless = !a.no_lossless;
  const format::ArchiveStats stats = format::write_object_archive(a.output, archive, wo);
  if (!a.depfile.empty()) {
    std::vector<std::filesystem::path> inputs = rep.inputs;
    if (read_environment) inputs.push_back(scene.environment.file->lexically_normal());
    pipeline::write_depfile(a.depfile, a.output, inputs);
  }
  if (a.json) {
    nlohmann::json j = {{"output", a.output},
                        {"preset", pipeline::preset_name(preset)},
                        {"preset_reason", preset_reason},
                        {"settings", s.to_json()},
                        {"seconds",
                         {{"import", rep.seconds_import},
                          {"atlas", rep.seconds_atlas},
                          {"visibility", rep.seconds_visibility},
                          {"brdf", rep.seconds_brdf}}},
                        {"texels", rep.texels},
                        {"texels_baked", rep.texels_baked},
                        {"rays", rep.rays},
                        {"rays_per_second", rep.rays_per_second},
                        {"mean_kept_nodes", rep.mean_kept_nodes},
                        {"visibility_truncation_error", rep.visibility_truncation_error},
                        {"visibility_error", rep.visibility_error},
                        {"only_what_is_required",
                         {{"unoccluded_texels", rep.unoccluded_texels},
                          {"mean_kept_nodes_unoccluded", rep.mean_kept_nodes_unoccluded},
                          {"mean_kept_nodes_occluded", rep.mean_kept_nodes_occluded},
                          {"uncovered_texels", rep.uncovered_texels},
                          {"bytes_saved_uncovered", rep.bytes_saved_uncovered},
                          {"bytes_saved_uniform_materials", rep.bytes_saved_uniform_materials}}},
                        {"details", rep.details},
                        {"sizes", sizes_json(stats)}};
    fmt::print("{}\n", j.dump(2));
    return;
  }
  if (a.quiet) return;
  fmt::print("baked {} -> {}\n", a.scene, a.output);
  fmt::print("  budget        {}\n", s.visibility.describe());
  fmt::print("  texels        {} baked of {} ({:.1f} kept nodes per texel)\n", rep.texels_baked,
             rep.texels, rep.mean_kept_nodes);
  fmt::print("  rays          {} ({:.2f} M rays/s)\n", rep.rays, rep.rays_per_second * 1e-6);
  fmt::print("  visibility    relative L2 error {:.4f} (truncation {:.4f})\n", rep.visibility_error,
             rep.visibility_truncation_error);
  fmt::print("  unoccluded    {} texels ({:.1f} nodes each; occluded ones {:.1f})\n",
             rep.unoccluded_texels, rep.mean_kept_nodes_unoccluded, rep.mean_kept_nodes_occluded);
  fmt::print(
      "  saved         {} bytes for {} uncovered texels, {} bytes of weight textures (uniform "
      "materials)\n",
      rep.bytes_saved_uncovered, rep.uncovered_texels, rep.bytes_saved_uniform_materials);
  fmt::print(
      "  time          import {:.1f} s, atlas {:.1f} s, visibility {:.1f} s, brdf {:.1f} s\n",
      rep.seconds_import, rep.seconds_atlas, rep.seconds_visibility, rep.seconds_brdf);
  for (const auto& at : rep.details["atlases"]) {
    fmt::print("  atlas         {}: {}x{}, {} charts, utilization {:.1f}%\n",
               at["mesh"].get<std::string>(), at["width"].get<int>(), at["height"].get<int>(),
               at["charts"].get<int>(), 100.0 * at["utilization"].get<double>());
  }
  print_sizes(stats);
}

}  // namespace

void register_bake(CLI::App& app) {
  auto a = std::make_shared<BakeArgs>();
  auto* cmd = app.add_subcommand(
      "bake", "Bake a scene into an object archive (visibility, BRDF slices, geometry)");
  cmd->add_option("scene", a->scene, "Scene file (.json, .gltf, .glb)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output, "Object archive to write (.glb)")->required();
  cmd->add_option("--preset", a->preset,
                  "paper (level 1, dense) or all-frequency (level 4, 64 kept nodes); default: "
                  "all-frequency when at least 20% of the environment's power comes from "
                  "directions brighter than 8x its mean (a sun), else paper; --level and the "
                  "budget flags override it");
  auto* level = cmd->add_option("--level", a->level,
                                "Basis level of the visibility (20 * 4^L leaves; default: the "
                                "preset's)")
                    ->check(CLI::Range(0, 7));
  auto* coeffs = cmd->add_option("--coeffs", a->coeffs,
                                 "Kept wavelet nodes per texel (3 coefficients each, + 20 roots)");
  auto* error = cmd->add_option("--error", a->error,
                                "Keep the fewest nodes reaching this relative L2 error per texel")
                    ->check(CLI::Range(0.0, 1.0));
  auto* dense =
      cmd->add_option("--dense", a->dense, "Every coefficient at this level (1: the paper's 80)")
          ->check(CLI::Range(0, 7));
  coeffs->excludes(error)->excludes(dense);
  error->excludes(dense);
  cmd->add_option("--below-horizon", a->horizon,
                  "V below the shading horizon, where the cosine-weighted BRDF is 0: one (no "
                  "coefficients: the budget goes to occluders) or zero (the hemisphere indicator)")
      ->capture_default_str();
  cmd->add_option("--rays-per-side", a->rays_per_side, "m: m^2 stratified rays per leaf")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  cmd->add_option("--atlas-res", a->atlas_res, "Atlas resolution per mesh (texels per side)")
      ->check(CLI::Range(8, 16384))
      ->capture_default_str();
  cmd->add_option("--atlas-density", a->atlas_density,
                  "Texels per metre instead of a fixed resolution")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--ground-extent", a->ground_extent,
                  "Ground texture covers this times the objects' size")
      ->capture_default_str();
  cmd->add_option("--subdiv", a->subdiv, "Subdivision levels for every mesh (default: the scene's)")
      ->check(CLI::Range(0, 8));
  cmd->add_option("--encoding", a->encoding,
                  "Coefficient encoding: snorm16, snorm8, float16, float32")
      ->capture_default_str();
  cmd->add_option("--bands", a->bands, "Band depth edges, comma separated (default 0,2,4,..,L)");
  cmd->add_option("--brdf-error", a->brdf_error, "Relative L2 error target of each BRDF slice")
      ->capture_default_str();
  cmd->add_option("--views", a->views,
                  "View slices per side for view-dependent lobes (n x n over the hemisphere; "
                  "an odd n has one at the normal, n = 2 horizon ones only; 0: the preset's, "
                  "8 for paper; all-frequency: 32, and up to 64 for a GGX lobe sharper than that "
                  "grid, from its roughness, 56 at 0.3; n: every lobe at n, up to 64)")
      ->check(CLI::Range(0, int(pipeline::kMaxViewsPerSide)))
      ->capture_default_str();
  cmd->add_flag("--no-lossless", a->no_lossless, "Skip the zstd stage");
  cmd->add_option("--threads", a->threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--shard", a->shard, "Bake only shard I of N (I/N), for `trillium merge`");
  cmd->add_option("--depfile", a->depfile,
                  "Also write a Make/Ninja depfile naming the output and every file read (scene, "
                  "meshes, textures, and the environment when it chose the preset)");
  cmd->add_flag("--json", a->json, "Print a JSON report");
  cmd->add_flag("-q,--quiet", a->quiet, "No progress bars or report");
  cmd->callback([a, level, coeffs, error, dense] {
    a->level_given = level->count() > 0;
    a->budget_given = coeffs->count() + error->count() + dense->count() > 0;
    run_bake(*a);
  });
}

}  // namespace trillium::cli
