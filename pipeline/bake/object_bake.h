// The asset build step: a scene becomes an object archive (format/container/archive.h).
//
//   import (pipeline/import) -> subdivide (pipeline/subdivide) -> atlases (pipeline/parameterize)
//   -> per texel: visibility leaf means (pipeline/visibility) -> budget (pipeline/quantize)
//   -> per material: lobes and weights (material_plan.h), each lobe's view slices
//      (pipeline/slices) -> budget, and each view-dependent lobe's albedo samples (the runtime's
//      energy correction, format/conventions/view_grid.h) -> the archive.
//
// Texels are independent, so they run in parallel (oneTBB) into fixed slots: the archive's bytes
// depend only on the scene and BakeSettings::to_json(), never on the thread count. With
// shard_count N > 1 only the shard's contiguous range of texels (all textures, in order) is
// traced; the others hold the zero function, and `merge_shards` joins N such archives into the
// bytes a single bake writes.
#pragma once

#include <filesystem>
#include <vector>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "format/container/archive.h"
#include "format/scene/scene.h"
#include "pipeline/bake/bake_settings.h"

namespace trillium::pipeline {

struct BakeReport {
  double seconds_import = 0, seconds_atlas = 0, seconds_visibility = 0, seconds_brdf = 0;
  uint64_t rays = 0, texels = 0, texels_baked = 0;
  double rays_per_second = 0;
  // Relative L2 error of the stored visibility against the full-level (unquantized) functions:
  // sqrt(sum of errors^2 / sum of energies) over the baked texels; truncation alone and with
  // quantization.
  double visibility_truncation_error = 0, visibility_error = 0;
  double mean_kept_nodes = 0;
  // Only what the scene requires (issue #7): texels no ray of which hit anything, and the kept
  // nodes they and the others average; what storing nothing for uncovered texels and no weight
  // texture for uniform materials saves against storing them (bytes at the set's encoding).
  uint64_t unoccluded_texels = 0;
  double mean_kept_nodes_unoccluded = 0, mean_kept_nodes_occluded = 0;
  uint64_t uncovered_texels = 0, bytes_saved_uncovered = 0, bytes_saved_uniform_materials = 0;
  nlohmann::json details = nlohmann::json::object();  // imports, atlases, lobes: for --json
  // Every file the bake read (pipeline::LoadedScene::inputs): what a depfile lists.
  std::vector<std::filesystem::path> inputs;
};

format::ObjectArchive bake_object(const scene::Scene& scene, const BakeSettings& settings,
                                  BakeReport* report = nullptr);

// Joins the archives of `--shard i/N` bakes (any order) into the single bake's archive. Throws
// std::invalid_argument naming the problem for missing, duplicate or mismatched shards.
format::ObjectArchive merge_shards(const std::vector<format::ObjectArchive>& shards,
                                   const std::vector<std::string>& names);

}  // namespace trillium::pipeline
