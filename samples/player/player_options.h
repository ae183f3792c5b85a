// The player's command line (trillium-player --help lists every flag with its default) and how
// it combines with a scene file: --scene supplies the camera, the image size and the
// environment's rotation and intensity; explicit flags override it; without either, the light
// archive's own defaults (LightArchive::rotation_deg, intensity) and a 35-degree camera on the
// scene's bounding box apply.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "runtime/scene/resident_scene.h"
#include "runtime/scene/shading_options.h"

namespace trillium::player {

struct PlayerArgs {
  std::string object;
  std::vector<std::string> lights;
  std::string scene;
  bool headless = false;
  // Flags as given ("" or nullopt: not given).
  std::string camera, size, mode = "auto", tonemap = "pbr-neutral";
  std::string table_lookup = "interpolate", texel_filter = "bilinear", background = "environment";
  std::string shading = "compute";
  std::optional<double> env_rotation, intensity;
  double exposure = 0.0;
  int ssaa = 1, frames = 1, paper_level = 1, light_index = 0, bands = 8, cap = 0,
      resident_bands = 1;
  bool no_normal_maps = false, sliced_lobes = false, no_stream = false, json = false, quiet = false;
  bool cpu = false;  // headless on the CPU evaluator (runtime/cpu), timed by wall clock
  format::ResourceBudget budget;  // --max-* (format/container/limits.h)
  std::string out;
  std::vector<std::string> normal_maps;  // MATERIAL=FILE[:SCALE]
  // Window only.
  std::string screenshot_dir = ".";
  int screenshot_after = 0;  // > 0: take a screenshot after that many frames, then quit
  int quit_after = 0;        // > 0: quit after that many frames
};

// Adds every flag to `app` (the player's only command).
void add_flags(CLI::App& app, PlayerArgs& args);

// What the session renders with, all sources combined.
struct ResolvedSettings {
  runtime::ShadingOptions shading;
  runtime::ImageSpec image;
  bool camera_given = false;  // by --camera or --scene (else framed on the scene's bounds)
  runtime::SceneOptions scene_options;
};

// Throws std::invalid_argument naming the flag (or the scene file and its JSON pointer).
ResolvedSettings resolve_settings(const PlayerArgs& args);
// "px,py,pz,tx,ty,tz[,fov]" -> camera; "WxH" -> size.
runtime::CameraSpec parse_camera(const std::string& text);
void parse_size(const std::string& text, int* width, int* height);
// Fills in what depends on the loaded scene: the light's default rotation and intensity where
// neither a flag nor the scene file gave one, the framing camera where none was given.
void finish_settings(const PlayerArgs& args, const runtime::ResidentScene& scene,
                     ResolvedSettings& s);

}  // namespace trillium::player
