// The prefiltered environment (docs/design.md §1, §4): an equal-area
// octahedral map (format/conventions/octahedral_map.h) of base_size^2 texels, each the mean
// radiance over its solid angle 4 pi / base_size^2, and its full mip chain of 2 x 2 means.
//
// Base texels by energy-exact splatting: every equirectangular texel (a constant-radiance patch)
// is cut into s x s sub-patches of equal solid angle (uniform in longitude and in cos(latitude)),
// each adds radiance x its solid angle to the octahedral texel holding its centre; the sun disk
// is cut into K x K equal-solid-angle cells likewise; a constant adds to every texel exactly.
// Total power is conserved exactly (to rounding); a texel's value is exact but for the
// sub-patches that straddle its border (a fraction ~1/s of its edge patches), with s chosen so
// that sub-patches are at most an eighth of an octahedral texel across: on smooth maps a base texel
// is within ~2% of its exact mean (measured), its mips within ~1%.
// Maps coarser than the base (down to 1 x 1) are cut as finely as that rule asks.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "format/container/archive.h"
#include "pipeline/lighting/environment_source.h"

namespace trillium::pipeline {

struct PrefilterOptions {
  int base_size = 0;  // power of two; 0: default_base_size()
};

// The next power of two >= a quarter of the map's width (the map's detail at every basis level
// up to 7), within [64, 4096]; 256 for analytic environments.
int default_base_size(const EnvironmentSource& env);

// Base level means, row-major (row j = increasing v), base_size^2 texels.
std::vector<glm::dvec3> octahedral_base_means(const EnvironmentSource& env, int base_size);

// The full mip chain in double: chain[m] has max(base >> m, 1)^2 texels, chain[m + 1] the 2 x 2
// means of chain[m].
std::vector<std::vector<glm::dvec3>> octahedral_mip_chain(std::vector<glm::dvec3> base,
                                                          int base_size);

// The largest stored texel of a scaled map: half of float16's 65504, so the largest stored
// value keeps a factor 2 of headroom.
inline constexpr double kScaledPeak = 32768.0;

// The archive's scale for a map whose largest radiance is `peak`: 1 when it fits float16
// (so the archive is what format 1.0 wrote), else the smallest power of two that brings it to
// at most kScaledPeak.
double prefiltered_scale(double peak);

// The format's PrefilteredEnvironment (float16 RGB, full mip chain, radiance = texel * scale
// with scale = prefiltered_scale(the largest radiance)). Throws for a non-finite value.
format::PrefilteredEnvironment build_prefiltered(const EnvironmentSource& env,
                                                 const PrefilterOptions& opt = {});
// The same from a chain already computed by octahedral_mip_chain() (so a caller that also needs
// the chain, e.g. for the rotation table, filters the map once); `name` names it in errors.
format::PrefilteredEnvironment encode_prefiltered(const std::vector<std::vector<glm::dvec3>>& chain,
                                                  int base_size, const std::string& name);

}  // namespace trillium::pipeline
