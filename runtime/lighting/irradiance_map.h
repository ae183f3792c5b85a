// The remainder's irradiance map: what a Lambert lobe (1/pi cos, pipeline/slices/lobe_model.h)
// receives from the capped remainder R of a split environment (light_split.h) when nothing is in
// the way, as a function of the normal n in the map frame:
//
//   E_R(n) = integral of R(w) max(n . w, 0) / pi dw
//
// Layout: size x size RGB float16 texels of the equal-area octahedral map (as the prefiltered
// chain's base level, format/conventions/octahedral_map.h), E_R at each texel centre's
// direction, in the chain's stored units. Read with OctahedralMipChain::bilinear at level 0
// (CPU) or trillium_octa_bilinear (GLSL). The lookup mode shades a Lambert-only sample as
// E_R(n) + sum_s P_s max(n . d_s, 0) / pi minus what its occlusion takes away
// (docs/all-frequency-lighting.md, "Occlusion form"); the sources' part is evaluated exactly per
// sample, so only R, which the cap keeps bounded and smooth, goes through the map.
//
// Accuracy: each output texel sums R's texels of the finest level with at most kIrradianceSource
// texels per side (each at its centre direction, with its exact solid angle), in double, then
// rounds to float16 (2^-11 relative). Bilinear reading is first-order accurate where a cell
// straddles one of the octahedral map's fold lines (E is smooth on the sphere, the map's
// parameterisation is not), so the worst error halves with each doubling of kIrradianceSize:
// tests/runtime/cpu/light_tree_test.cpp (UnoccludedIrradiance) measures 2.2e-3 (a sky gradient)
// and 3.3e-3 (forest.exr) of the peak irradiance at 256. Building the map costs
// kIrradianceSize^2 x kIrradianceSource^2 (268 M) multiply-adds per light archive at load.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/lighting/light_split.h"

namespace trillium::lighting {

inline constexpr int kIrradianceSize = 256;   // texels per side of the map
inline constexpr int kIrradianceSource = 64;  // R's level read: at most this many texels a side

// The map of `split`'s remainder (RGB float16, kIrradianceSize^2 texels, row-major).
std::vector<uint16_t> remainder_irradiance(const SplitEnvironment& split,
                                           int size = kIrradianceSize);

}  // namespace trillium::lighting
