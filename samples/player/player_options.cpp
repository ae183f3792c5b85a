#include "samples/player/player_options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>
#include <glm/geometric.hpp>

#include "format/image/image.h"
#include "format/scene/scene.h"
#include "runtime/scene/render_frame.h"

namespace trillium::player {

void add_flags(CLI::App& app, PlayerArgs& a) {
  app.add_option("object", a.object, "Object archive (.glb)")->required();
  app.add_option("--light", a.lights, "Light archive (.glb); repeat to switch between several")
      ->required();
  app.add_option("--scene", a.scene,
                 "Scene file: camera, image size, environment rotation and intensity");
  app.add_flag("--headless", a.headless, "Render through EGL without a window");
  app.add_flag("--cpu", a.cpu,
               "Headless: render with the CPU evaluator instead of OpenGL (wall ms per frame)");
  app.add_option("--camera", a.camera, "px,py,pz,tx,ty,tz[,fov_y_deg] (up +Y)");
  app.add_option("--size", a.size, "Image size WxH (default: the scene's, else 512x512)");
  app.add_option("--mode", a.mode,
                 "auto, paper, wavelet-lookup or wavelet-table; auto: paper for a level-1 or 2 "
                 "object with a rotation table in the light (the paper preset), else "
                 "wavelet-table for a table at the object's level beside a prefiltered map (as "
                 "accurate as the lookup, faster), else wavelet-lookup with a prefiltered map "
                 "(the all-frequency preset), else wavelet-table")
      ->capture_default_str();
  app.add_option("--paper-level", a.paper_level, "Paper mode's level (1: 80, 2: 320 coefficients)")
      ->capture_default_str();
  app.add_option("--table-lookup", a.table_lookup, "Rotation table lookup: nearest or interpolate")
      ->capture_default_str();
  app.add_option("--texel-filter", a.texel_filter, "Visibility texels: nearest or bilinear")
      ->capture_default_str();
  app.add_option("--light-index", a.light_index, "Which --light to start with (0-based)")
      ->capture_default_str();
  app.add_option("--env-rotation", a.env_rotation,
                 "Environment rotation about +Y, degrees (default: "
                 "the scene's, else the light archive's)");
  app.add_option("--intensity", a.intensity,
                 "Environment intensity (default: the scene's, else the archive's)");
  app.add_option("--exposure", a.exposure, "Exposure in stops (display only)")
      ->capture_default_str();
  app.add_option("--tonemap", a.tonemap, "pbr-neutral, aces or linear (display and PNG)")
      ->capture_default_str();
  app.add_option("--background", a.background, "environment or black")->capture_default_str();
  app.add_option("--ssaa", a.ssaa, "N x N samples per pixel, box-averaged")->capture_default_str();
  app.add_option("--bands", a.bands, "Budget: visibility bands read (1..8)")->capture_default_str();
  app.add_option("--cap", a.cap,
                 "Budget: at most this many nodes per texel, coarse bands first (0: all)")
      ->capture_default_str();
  app.add_option("--resident-bands", a.resident_bands,
                 "Bands loaded before the first frame (the rest "
                 "stream)")
      ->capture_default_str();
  app.add_flag("--no-stream", a.no_stream, "Upload every band before the first frame");
  app.add_option("--shading", a.shading, "Shading pass: compute or fragment")
      ->capture_default_str();
  app.add_option("--normal-map", a.normal_maps,
                 "MATERIAL=FILE[:SCALE]: a tangent-space normal map");
  app.add_flag("--no-normal-maps", a.no_normal_maps, "Ignore normal maps");
  app.add_flag("--sliced-lobes", a.sliced_lobes,
               "Shade glossy lobes by their view slices' blend alone, not in the occlusion form "
               "(the exact lobe against the unoccluded light; for comparison)");
  app.add_option("--frames", a.frames, "Headless: frames to render (timed)")->capture_default_str();
  app.add_option("--out", a.out,
                 "Headless: output image (.png tone-mapped sRGB, .exr linear RGBA, "
                 "A = coverage)");
  app.add_flag("--json", a.json,
               "Headless: print a JSON report (per-frame GPU times, memory, uploads)");
  app.add_flag("-q,--quiet", a.quiet, "No log on stderr");
  app.add_option("--screenshot-dir", a.screenshot_dir, "Window: folder of screenshots (key P)")
      ->capture_default_str();
  app.add_option("--screenshot-after", a.screenshot_after,
                 "Window: screenshot after N frames, then quit "
                 "(0: never)")
      ->capture_default_str();
  app.add_option("--quit-after", a.quit_after, "Window: quit after N frames (0: never)")
      ->capture_default_str();
  app.add_option("--max-decoded-bytes", a.budget.decoded_bytes,
                 "Resource budget: decoded bytes of every bufferView reference of an archive")
      ->capture_default_str();
  app.add_option("--max-decompressions", a.budget.decompressions,
                 "Resource budget: references to compressed bufferViews of an archive")
      ->capture_default_str();
  app.add_option("--max-atlas-texels", a.budget.atlas_texels,
                 "Resource budget: texels of the object's visibility textures")
      ->capture_default_str();
  app.add_option("--max-host-bytes", a.budget.host_bytes,
                 "Resource budget: host bytes the resident scene plans")
      ->capture_default_str();
  app.add_option("--max-gpu-bytes", a.budget.gpu_bytes,
                 "Resource budget: GPU bytes the resident scene plans")
      ->capture_default_str();
}

runtime::CameraSpec parse_camera(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t end = 0;
    double x = 0;
    try {
      x = std::stod(item, &end);
    } catch (const std::exception&) {
      end = 0;
    }
    if (end == 0 || end != item.size() || !std::isfinite(x)) {
      throw std::invalid_argument(
          fmt::format("--camera: '{}' is not a number (expected px,py,pz,tx,ty,tz[,fov])", item));
    }
    v.push_back(x);
  }
  if (v.size() != 6 && v.size() != 7) {
    throw std::invalid_argument(
        fmt::format("--camera: {} numbers, expected 6 or 7 (px,py,pz,tx,ty,tz[,fov])", v.size()));
  }
  runtime::CameraSpec c;
  c.position = {v[0], v[1], v[2]};
  c.target = {v[3], v[4], v[5]};
  if (v.size() == 7) c.fov_y_deg = v[6];
  if (glm::length(c.target - c.position) == 0.0)
    throw std::invalid_argument("--camera: position equals target");
  if (!(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0)) {
    throw std::invalid_argument(
        fmt::format("--camera: field of view {} outside (0, 180)", c.fov_y_deg));
  }
  return c;
}

void parse_size(const std::string& s, int* w, int* h) {
  const size_t x = s.find_first_of("xX");
  bool ok = x != std::string::npos;
  if (ok) {
    try {
      size_t ew = 0, eh = 0;
      *w = std::stoi(s.substr(0, x), &ew);
      *h = std::stoi(s.substr(x + 1), &eh);
      ok = ew == x && eh == s.size() - x - 1 && *w > 0 && *h > 0 && *w <= 16384 && *h <= 16384;
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok)
    throw std::invalid_argument(
        fmt::format("--size: expected WIDTHxHEIGHT in 1..16384, got '{}'", s));
}

namespace {

runtime::NormalMapSource parse_normal_map(const std::string& spec) {
  const size_t eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
    throw std::invalid_argument(
        fmt::format("--normal-map: expected MATERIAL=FILE[:SCALE], got '{}'", spec));
  }
  runtime::NormalMapSource n;
  n.material = spec.substr(0, eq);
  std::string file = spec.substr(eq + 1);
  const size_t colon = file.rfind(':');
  if (colon != std::string::npos) {
    try {
      size_t end = 0;
      n.scale = std::stof(file.substr(colon + 1), &end);
      if (end == file.size() - colon - 1)
        file = file.substr(0, colon);
      else
        n.scale = 1.0f;
    } catch (const std::exception&) {
      n.scale = 1.0f;
    }
  }
  n.image = std::make_shared<image::Image>(image::read_image(file, false));
  return n;
}

}  // namespace

ResolvedSettings resolve_settings(const PlayerArgs& a) {
  ResolvedSettings s;
  runtime::ShadingOptions& o = s.shading;
  o.mode = a.mode == "auto" ? runtime::ShadingMode::kWaveletLookup  // set by finish_settings
                            : runtime::parse_shading_mode(a.mode);
  o.table_lookup = runtime::parse_table_lookup(a.table_lookup);
  o.texel_filter = runtime::parse_texel_filter(a.texel_filter);
  o.background = runtime::parse_background(a.background);
  o.tone_mapper = image::parse_tone_mapper(a.tonemap);
  o.exposure_stops = a.exposure;
  o.paper_level = a.paper_level;
  o.light = a.light_index;
  o.band_limit = a.bands;
  o.node_cap = a.cap;
  o.normal_maps = !a.no_normal_maps;
  o.exact_lobes = !a.sliced_lobes;
  if (a.light_index < 0 || size_t(a.light_index) >= a.lights.size()) {
    throw std::invalid_argument(
        fmt::format("--light-index {}: {} light archives given", a.light_index, a.lights.size()));
  }
  if (a.ssaa < 1 || a.ssaa > 8)
    throw std::invalid_argument(fmt::format("--ssaa {}: expected 1..8", a.ssaa));
  if (a.bands < 1 || a.bands > 8)
    throw std::invalid_argument(fmt::format("--bands {}: expected 1..8", a.bands));
  if (a.cap < 0) throw std::invalid_argument(fmt::format("--cap {}: expected >= 0", a.cap));
  if (a.frames < 1)
    throw std::invalid_argument(fmt::format("--frames {}: expected >= 1", a.frames));
  if (a.cpu && !a.headless) throw std::invalid_argument("--cpu needs --headless");
  if (a.shading != "compute" && a.shading != "fragment") {
    throw std::invalid_argument(
        fmt::format("--shading '{}': expected compute or fragment", a.shading));
  }
  if (!a.out.empty()) {
    std::string ext = std::filesystem::path(a.out).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".png" && ext != ".exr") {
      throw std::invalid_argument(fmt::format("--out {}: expected a .png or .exr file", a.out));
    }
    if (!a.headless)
      throw std::invalid_argument("--out needs --headless (the window saves screenshots with P)");
  }
  s.image.ssaa = a.ssaa;
  s.image.width = 512;
  s.image.height = 512;
  std::optional<double> rotation, intensity;
  if (!a.scene.empty()) {
    const scene::Scene sc = scene::load_scene(a.scene);
    s.image.width = sc.width;
    s.image.height = sc.height;
    s.image.camera.position = sc.camera.position;
    s.image.camera.target = sc.camera.target;
    s.image.camera.up = sc.camera.up;
    s.image.camera.fov_y_deg = sc.camera.fov_y_deg;
    s.camera_given = true;
    rotation = sc.environment.rotation_deg;
    intensity = sc.environment.intensity;
    for (const auto& [name, m] : sc.materials) {
      if (!m.normal_texture) continue;
      runtime::NormalMapSource n;
      n.material = name;
      n.scale = float(m.normal_scale);
      n.image = std::make_shared<image::Image>(image::read_image(*m.normal_texture, false));
      s.scene_options.normal_maps.push_back(std::move(n));
    }
    s.scene_options.ignore_unknown_materials = true;
  }
  if (!a.camera.empty()) {
    s.image.camera = parse_camera(a.camera);
    s.camera_given = true;
  }
  if (!a.size.empty()) parse_size(a.size, &s.image.width, &s.image.height);
  if (a.env_rotation) rotation = a.env_rotation;
  if (a.intensity) intensity = a.intensity;
  o.env_rotation_deg = rotation.value_or(NAN);
  o.intensity = intensity.value_or(NAN);
  for (const std::string& spec : a.normal_maps)
    s.scene_options.normal_maps.push_back(parse_normal_map(spec));
  s.scene_options.budget = a.budget;
  return s;
}

void finish_settings(const PlayerArgs& a, const runtime::ResidentScene& scene,
                     ResolvedSettings& s) {
  const runtime::LightData& l = scene.lights.at(size_t(s.shading.light));
  if (a.mode == "auto") {
    s.shading.mode = runtime::default_shading_mode(scene, s.shading.light);
    if (s.shading.mode == runtime::ShadingMode::kPaper) s.shading.paper_level = scene.level;
  }
  if (std::isnan(s.shading.env_rotation_deg)) s.shading.env_rotation_deg = l.default_rotation_deg;
  if (std::isnan(s.shading.intensity)) s.shading.intensity = l.default_intensity;
  if (!s.camera_given) s.image.camera = runtime::frame_bounds(scene, s.image.camera.fov_y_deg);
}

}  // namespace trillium::player
