#include "runtime/scene/render_frame.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <glm/geometric.hpp>

#include "format/conventions/camera.h"
#include "format/conventions/environment_mapping.h"

namespace trillium::runtime {

void check_shading_options(const ResidentScene& scene, const ShadingOptions& o) {
  if (o.light < 0 || size_t(o.light) >= scene.lights.size()) {
    throw ResidentSceneError(
        fmt::format("light {} of {} light archives", o.light, scene.lights.size()));
  }
  const LightData& light = scene.lights[size_t(o.light)];
  switch (o.mode) {
    case ShadingMode::kWaveletLookup:
      if (!light.has_prefiltered) {
        throw ResidentSceneError(
            fmt::format("{}: wavelet-lookup mode needs a prefiltered environment "
                        "(this archive has only a rotation table)",
                        light.name));
      }
      break;
    case ShadingMode::kWaveletTable:
      scene.wavelet_table(o.light);  // throws with the reason
      break;
    case ShadingMode::kPaper:
      if (o.paper_level < 1 || o.paper_level > 2) {
        throw ResidentSceneError(
            fmt::format("paper level {} (the paper's mode is level 1 or 2)", o.paper_level));
      }
      scene.paper_table(o.light, o.paper_level);
      scene.paper_data(o.paper_level);
      break;
  }
  if (o.band_limit < 1)
    throw ResidentSceneError(fmt::format("band limit {} (at least 1)", o.band_limit));
  if (o.node_cap < 0) throw ResidentSceneError(fmt::format("node cap {} (0: none)", o.node_cap));
}

ShadingMode default_shading_mode(const ResidentScene& scene, int light) {
  const LightData& l = scene.lights.at(size_t(light));
  if ((scene.level == 1 || scene.level == 2) && l.has_table) return ShadingMode::kPaper;
  // A table at the object's level beside a prefiltered map (for the occlusion form): as accurate
  // as the lookup and faster (bunny-forest, level 4: 47.52 against 47.61 dB; 139 against 769 ms
  // per 128^2 frame on the CPU, 1424 against 1750 ms on llvmpipe).
  if (l.has_table && l.has_prefiltered && l.table_level >= scene.level) {
    return ShadingMode::kWaveletTable;
  }
  if (l.has_prefiltered) return ShadingMode::kWaveletLookup;
  return ShadingMode::kWaveletTable;
}

const PackedTable* mode_table(const ResidentScene& scene, const ShadingOptions& o) {
  if (o.mode == ShadingMode::kWaveletTable) return &scene.wavelet_table(o.light);
  if (o.mode == ShadingMode::kPaper) return &scene.paper_table(o.light, o.paper_level);
  return nullptr;
}

namespace {

void check_image(int width, int height, int ssaa) {
  if (width < 1 || height < 1 || ssaa < 1) {
    throw ResidentSceneError(
        fmt::format("image {} x {} with {} x {} samples per pixel", width, height, ssaa, ssaa));
  }
}

}  // namespace

gpu::RenderFrame make_render_frame(const ResidentScene& scene, const ShadingOptions& o,
                                   const ImageSpec& image) {
  check_shading_options(scene, o);
  check_image(image.width, image.height, image.ssaa);
  return make_render_frame(
      scene, o,
      conventions::make_camera(image.camera.position, image.camera.target, image.camera.up,
                               image.camera.fov_y_deg, image.width, image.height),
      image.ssaa);
}

gpu::RenderFrame make_render_frame(const ResidentScene& scene, const ShadingOptions& o,
                                   const conventions::CameraFrame& cam, int ssaa) {
  check_shading_options(scene, o);
  check_image(cam.width, cam.height, ssaa);
  gpu::RenderFrame f{};
  f.camera_position = glm::vec4(glm::vec3(cam.position), 1.0f);
  f.camera_forward = glm::vec4(glm::vec3(cam.forward), 0.0f);
  f.camera_right = glm::vec4(glm::vec3(cam.right), 0.0f);
  f.camera_up = glm::vec4(glm::vec3(cam.up), 0.0f);
  f.image = glm::vec4(float(cam.tan_half_fov_x), float(cam.tan_half_fov_y), float(cam.width),
                      float(cam.height));
  // Columns of R_y(phi): the images of the axes under conventions::rotate_y.
  f.env_rotation0 =
      glm::vec4(glm::vec3(conventions::rotate_y({1, 0, 0}, o.env_rotation_deg)), 0.0f);
  f.env_rotation1 =
      glm::vec4(glm::vec3(conventions::rotate_y({0, 1, 0}, o.env_rotation_deg)), 0.0f);
  f.env_rotation2 =
      glm::vec4(glm::vec3(conventions::rotate_y({0, 0, 1}, o.env_rotation_deg)), 0.0f);
  const uint32_t n = static_cast<uint32_t>(ssaa);
  f.target.ssaa = n;
  f.target.width = n * uint32_t(cam.width);
  f.target.height = n * uint32_t(cam.height);
  const LightData& light = scene.lights[size_t(o.light)];
  // The stored prefiltered map is radiance / scale: the lookup mode's shading (linear in L) and
  // the background, which read it, multiply the scale back with the intensity.
  const double map_factor = light.has_prefiltered ? light.prefiltered_scale : 1.0;
  const double surface = o.mode == ShadingMode::kWaveletLookup ? map_factor : 1.0;
  // The occlusion form's unoccluded irradiance comes from the prefiltered map's split (stored
  // units): its factor relative to the surface factor, 0 without a prefiltered map.
  const double irradiance = light.has_prefiltered ? map_factor / surface : 0.0;
  f.light = glm::vec4(float(o.intensity * surface), float(o.intensity * map_factor),
                      float(irradiance), 0.0f);
  const bool env_background = o.background == Background::kEnvironment && light.has_prefiltered;
  f.mode.shading = uint32_t(o.mode);
  f.mode.table_interpolate = o.table_lookup == TableLookup::kInterpolate ? 1u : 0u;
  f.mode.texel_bilinear = o.texel_filter == TexelFilter::kBilinear ? 1u : 0u;
  f.mode.background = env_background ? 1u : 0u;
  f.budget.band_limit = uint32_t(std::min(o.band_limit, TRILLIUM_MAX_BANDS));
  f.budget.node_cap = uint32_t(o.node_cap);
  f.budget.paper_level = uint32_t(o.paper_level);
  f.budget.v_level = uint32_t(scene.level);
  f.table.grid = TRILLIUM_RENDER_NONE;
  if (const PackedTable* t = mode_table(scene, o)) {
    const RotationTables& r = light.rotations;
    f.table.grid = r.kind == conventions::RotationGrid::Kind::kEulerZyz ? TRILLIUM_GRID_EULER_ZYZ
                                                                        : TRILLIUM_GRID_HOPF_ICOSA;
    f.table.dim0 = r.dims[0];
    f.table.dim1 = r.dims[1];
    f.table.dim2 = r.dims[2];
    f.table_layout.samples = r.samples;
    f.table_layout.stride = t->stride;
    f.hopf = {r.root_edges, r.inner, r.leaf_corners, r.vertex_frames};
  }
  f.records_a = scene.records_a;
  f.records_b = scene.records_b;
  f.words_a = scene.words_a;
  // Normal maps and exact lobes can be switched off without repacking.
  f.target.normal_maps = o.normal_maps ? 1u : 0u;
  f.words_a.exact_lobes = o.exact_lobes ? 1u : 0u;
  return f;
}

CameraSpec frame_bounds(const ResidentScene& scene, double fov_y_deg) {
  const glm::dvec3 lo(scene.bounds_min), hi(scene.bounds_max);
  const glm::dvec3 c = 0.5 * (lo + hi);
  const double r = std::max(0.5 * glm::length(hi - lo), 1e-3);
  const double dist = r / std::sin(fov_y_deg * 3.14159265358979323846 / 360.0);
  CameraSpec cam;
  cam.target = c;
  cam.position = c + dist * glm::normalize(glm::dvec3(0.6, 0.45, 1.0));
  cam.fov_y_deg = fov_y_deg;
  return cam;
}

}  // namespace trillium::runtime
