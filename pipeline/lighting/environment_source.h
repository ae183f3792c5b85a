// A lighting environment as the pipeline integrates it, in the frame of its map (unrotated, at
// intensity 1: rotation and intensity are applied at render time, format/container/archive.h):
//
//   L(d) = map(d) + constant + sun(d)
//
//   map       an equirectangular image of constant-radiance texels (docs/design.md §1), RGB
//   constant  radiance in every direction
//   sun       a disk of uniform radiance: directions within angular_radius of its direction
//
// The scene's sun direction is in world space; it is stored here in the map's frame
// (R_y(rotation) d), so that rotating the whole environment at render time turns it with the map.
//
// Validation (issue #4): a map with a NaN, an infinity or a negative value is refused, naming
// the first bad pixel, unless clamping is asked for (NaN and negatives become 0, +inf the largest
// finite half float, 65504, and a warning counts them); a map that is not 2:1 (or 1 x 1, a
// constant) is refused with the supported layouts listed. Slightly negative texels, no further
// below 0 than 1e-2 of the map's mean |value| (the rounding noise of filtered HDRs such as
// Blender's bundled maps), are zeroed with a warning and never refused. Warnings go to
// opt.warnings, or to stderr when it is null.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "format/image/image.h"
#include "format/scene/scene.h"

namespace trillium::pipeline {

struct EnvironmentSource {
  std::shared_ptr<const image::Image> map;  // RGB, 2:1; null for analytic-only environments
  std::string name;                         // the file, or "analytic"
  glm::dvec3 constant{0.0};
  struct Disk {
    glm::dvec3 direction{0.0, 1.0, 0.0};  // unit, map frame
    double angular_radius = 0.0;          // radians
    glm::dvec3 radiance{0.0};
    double solid_angle() const;  // 2 pi (1 - cos r)
  };
  std::optional<Disk> sun;

  // Radiance in map-frame direction d: nearest texel of the map plus the analytic parts.
  glm::dvec3 radiance(const glm::dvec3& d) const;
  // The integral of L over the sphere (RGB, W/m^2/sr * sr): for energy checks.
  glm::dvec3 total_power() const;
};

struct EnvironmentLoadOptions {
  bool clamp = false;
  std::vector<std::string>* warnings = nullptr;  // where clamp reports go
};

// From a scene's environment description (file and/or analytic parts).
EnvironmentSource load_environment(const scene::Environment& env,
                                   const EnvironmentLoadOptions& opt = {});
// From an environment map file alone.
EnvironmentSource load_environment_file(const std::filesystem::path& file,
                                        const EnvironmentLoadOptions& opt = {});
// Validates (and with opt.clamp repairs) a decoded map; `name` is used in messages.
void validate_environment_map(image::Image& map, const std::string& name,
                              const EnvironmentLoadOptions& opt);

}  // namespace trillium::pipeline
