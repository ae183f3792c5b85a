#include "pipeline/bake/preset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "format/conventions/environment_mapping.h"

namespace trillium::pipeline {
namespace {

double largest(const glm::dvec3& v) {
  return std::max(v.x, std::max(v.y, v.z));
}

}  // namespace

double compact_power_share(const EnvironmentSource& env) {
  constexpr double kFourPi = 12.566370614359172953850573533118;
  // Radiance samples with their solid angles: the map's texels, the constant, the sun.
  double power = 0.0;
  const double constant = largest(env.constant);
  power += constant * kFourPi;
  const image::Image* map = env.map.get();
  auto texel = [&](int x, int y) {
    return largest({map->at(x, y, 0), map->at(x, y, 1), map->at(x, y, 2)}) + constant;
  };
  auto omega = [&](int y) {
    return map->width == 1 ? kFourPi
                           : conventions::equirect_texel_solid_angle(y, map->width, map->height);
  };
  if (map) {
    for (int y = 0; y < map->height; ++y) {
      for (int x = 0; x < map->width; ++x) power += (texel(x, y) - constant) * omega(y);
    }
  }
  const double sun_radiance = env.sun ? largest(env.sun->radiance) : 0.0;
  const double sun_omega = env.sun ? env.sun->solid_angle() : 0.0;
  power += sun_radiance * sun_omega;
  if (!(power > 0.0)) return 0.0;
  const double cap = kCompactOverMean * power / kFourPi;
  double compact = 0.0;
  if (map) {
    for (int y = 0; y < map->height; ++y) {
      for (int x = 0; x < map->width; ++x) compact += std::max(texel(x, y) - cap, 0.0) * omega(y);
    }
  }
  compact += std::max(sun_radiance + constant - cap, 0.0) * sun_omega;
  return compact / power;
}

PresetChoice choose_preset(const EnvironmentSource& env) {
  PresetChoice c;
  c.compact_share = compact_power_share(env);
  c.preset =
      c.compact_share >= kCompactShareForAllFrequency ? Preset::kAllFrequency : Preset::kPaper;
  c.reason = fmt::format(
      "preset {}: {:.0f}% of the environment's power comes from directions brighter than {:g}x "
      "its mean ({} {:.0f}%)",
      preset_name(c.preset), 100.0 * c.compact_share, kCompactOverMean,
      c.preset == Preset::kAllFrequency ? "all-frequency from" : "paper below",
      100.0 * kCompactShareForAllFrequency);
  return c;
}

const char* preset_name(Preset p) {
  return p == Preset::kAllFrequency ? "all-frequency" : "paper";
}

Preset parse_preset(const std::string& name) {
  if (name == "paper") return Preset::kPaper;
  if (name == "all-frequency") return Preset::kAllFrequency;
  throw std::invalid_argument("--preset: '" + name + "' is not paper or all-frequency");
}

}  // namespace trillium::pipeline
