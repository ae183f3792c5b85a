// The bake presets (README.md, "Choosing settings") and the rule that picks one from a scene's
// environment when the user names none:
//
//   paper          level 1, dense (the paper's 80 coefficients): soft lighting, where it is the
//                  most accurate per millisecond and per megabyte
//   all-frequency  level 4, the 64 largest wavelet nodes per texel: small bright lights, sharp
//                  shadows, glossy materials
//
// The rule: all-frequency when at least 20 % of the environment's power comes from compact bright
// sources, i.e. directions brighter than 8 times its mean radiance (the largest channel), which
// by construction cover less than 1/8 of the sphere; a level-1 projection smears such a source
// over 80 triangles of 9 degrees and cannot hold its shadow. The lookup mode separates the same
// directions as point sources (runtime/lighting/light_split.h).
#pragma once

#include <string>

#include "pipeline/lighting/environment_source.h"

namespace trillium::pipeline {

enum class Preset { kPaper, kAllFrequency };

inline constexpr double kCompactOverMean = 8.0;
inline constexpr double kCompactShareForAllFrequency = 0.2;

struct PresetChoice {
  Preset preset = Preset::kPaper;
  double compact_share = 0.0;  // of the environment's power
  std::string reason;          // one line for the log
};

// The share of the environment's power above kCompactOverMean x its mean radiance.
double compact_power_share(const EnvironmentSource& env);

PresetChoice choose_preset(const EnvironmentSource& env);

const char* preset_name(Preset p);
// "paper" or "all-frequency"; throws std::invalid_argument naming the value otherwise.
Preset parse_preset(const std::string& name);

}  // namespace trillium::pipeline
