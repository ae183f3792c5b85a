#include "pipeline/lighting/environment_source.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/geometric.hpp>

#include "format/conventions/environment_mapping.h"

namespace trillium::pipeline {

double EnvironmentSource::Disk::solid_angle() const {
  return 2.0 * std::numbers::pi * (1.0 - std::cos(angular_radius));
}

glm::dvec3 EnvironmentSource::radiance(const glm::dvec3& d) const {
  glm::dvec3 l = constant;
  if (map) {
    int col = 0, row = 0;
    conventions::equirect_texel(d, map->width, map->height, &col, &row);
    l += glm::dvec3(map->at(col, row, 0), map->at(col, row, 1), map->at(col, row, 2));
  }
  if (sun && glm::dot(glm::normalize(d), sun->direction) >= std::cos(sun->angular_radius))
    l += sun->radiance;
  return l;
}

glm::dvec3 EnvironmentSource::total_power() const {
  glm::dvec3 p = constant * (4.0 * std::numbers::pi);
  if (sun) p += sun->radiance * sun->solid_angle();
  if (map) {
    for (int y = 0; y < map->height; ++y) {
      const double omega = conventions::equirect_texel_solid_angle(y, map->width, map->height);
      for (int x = 0; x < map->width; ++x) {
        p += omega * glm::dvec3(map->at(x, y, 0), map->at(x, y, 1), map->at(x, y, 2));
      }
    }
  }
  return p;
}

namespace {

// Negative texels no further below 0 than this fraction of the map's mean |value| are rounding
// noise (Blender's bundled maps hold texels of -1e-5): zeroed with a warning, not refused.
constexpr double kSlightlyNegative = 1e-2;

float slightly_negative_threshold(const image::Image& map) {
  double sum = 0.0;
  size_t n = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        const float v = map.at(x, y, c);
        if (!std::isfinite(v)) continue;
        sum += std::fabs(double(v));
        ++n;
      }
    }
  }
  return n ? static_cast<float>(kSlightlyNegative * sum / double(n)) : 0.0f;
}

}  // namespace

void validate_environment_map(image::Image& map, const std::string& name,
                              const EnvironmentLoadOptions& opt) {
  // A single texel is a constant-radiance patch covering the whole sphere: a constant map, exact
  // under the texel convention (docs/design.md §1), as `trillium generate constant
  // --size 1x1` writes it and `trillium reference` reads it.
  const bool single_texel = map.width == 1 && map.height == 1;
  if (!single_texel && (map.width != 2 * map.height || map.height < 1)) {
    throw std::invalid_argument(fmt::format(
        "{}: a {}x{} image is not a supported environment layout; supported: equirectangular "
        "(latitude-longitude) maps of aspect 2:1 (width = 2 x height) or a single texel, as "
        "OpenEXR or Radiance .hdr",
        name, map.width, map.height));
  }
  if (map.channels < 3) {
    throw std::invalid_argument(
        fmt::format("{}: {} channel(s); an environment needs RGB", name, map.channels));
  }
  static const char* kChannel[] = {"R", "G", "B"};
  const float tolerated = slightly_negative_threshold(map);
  size_t repaired = 0, zeroed = 0;
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        float& v = map.at(x, y, c);
        if (std::isfinite(v) && v >= 0.0f) continue;
        if (std::isfinite(v) && v >= -tolerated) {
          v = 0.0f;
          ++zeroed;
          continue;
        }
        const char* what = std::isnan(v)   ? "NaN"
                           : std::isinf(v) ? (v > 0 ? "+infinity" : "-infinity")
                                           : "negative";
        if (!opt.clamp) {
          throw std::invalid_argument(fmt::format(
              "{}: pixel (x {}, y {}) channel {} is {} ({}); environments must be finite and "
              "non-negative (use --clamp to repair)",
              name, x, y, kChannel[c], what, v));
        }
        v = (std::isinf(v) && v > 0) ? 65504.0f : 0.0f;
        ++repaired;
      }
    }
  }
  auto warn = [&](std::string w) {
    if (opt.warnings) {
      opt.warnings->push_back(std::move(w));
    } else {
      fmt::print(stderr, "trillium: warning: {}\n", w);
    }
  };
  if (zeroed) {
    warn(
        fmt::format("{}: zeroed {} slightly negative values (down to -{:.3g}: {:g} of the map's "
                    "mean |value|, the rounding noise of filtered HDR maps)",
                    name, zeroed, tolerated, kSlightlyNegative));
  }
  if (repaired) {
    warn(fmt::format(
        "{}: clamped {} non-finite or negative values (NaN and negatives to 0, +inf to 65504)",
        name, repaired));
  }
  // Keep RGB only: the projections read three channels.
  if (map.channels != 3) {
    image::Image rgb(map.width, map.height, 3);
    for (size_t i = 0; i < map.pixel_count(); ++i) {
      for (int c = 0; c < 3; ++c) rgb.data[i * 3 + c] = map.data[i * map.channels + c];
    }
    map = std::move(rgb);
  }
}

EnvironmentSource load_environment_file(const std::filesystem::path& file,
                                        const EnvironmentLoadOptions& opt) {
  image::Image img = image::read_image(file, /*srgb_to_linear=*/true);
  validate_environment_map(img, file.string(), opt);
  EnvironmentSource s;
  s.map = std::make_shared<const image::Image>(std::move(img));
  s.name = file.string();
  return s;
}

EnvironmentSource load_environment(const scene::Environment& env,
                                   const EnvironmentLoadOptions& opt) {
  EnvironmentSource s;
  if (env.file) s = load_environment_file(*env.file, opt);
  s.name = env.file ? env.file->string() : "analytic";
  if (env.constant) s.constant = *env.constant;
  if (env.sun) {
    EnvironmentSource::Disk d;
    // World direction -> map frame: the map is looked up at R_y(rotation) d.
    d.direction = glm::normalize(conventions::rotate_y(env.sun->direction, env.rotation_deg));
    d.angular_radius = env.sun->angular_radius_deg * std::numbers::pi / 180.0;
    d.radiance = env.sun->radiance;
    s.sun = d;
  }
  if (!env.file && !env.constant && !env.sun) {
    throw std::invalid_argument(
        "environment: neither a file nor an analytic light (sun, constant)");
  }
  return s;
}

}  // namespace trillium::pipeline
