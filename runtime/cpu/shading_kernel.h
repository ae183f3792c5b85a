// The per-sample shading of the GL renderer, on the CPU: the same functions as
// shaders/render/render_shade.glsl, with the same float operations in the same order, reading the
// same packed arrays (kernel_data.h, shaders/render/render_layout.h). Its steps mirror their GLSL
// files one to one: surface_kernel (render_surface.glsl), triple_kernel (render_triple.glsl),
// light_tree (render_light.glsl), glossy (render_glossy.glsl). The GL parity test
// (tests/runtime/render) holds the two to 1e-3 relative per pixel.
//
// One sample: the camera ray through the continuous image point of sample (X, Y) of the
// N x N-supersampled target (Y down): ((X + 0.5) / N, (Y + 0.5) / N) in output pixels
// (docs/design.md §1). Where the id buffer names a triangle, the hit is the ray's
// intersection with its plane (barycentrics clamped to the triangle), so the attributes are
// perspective-correct by construction and both renderers compute them with the same formula;
// the local frame is make_local_frame(interpolated normal, interpolated frame tangent), turned
// by a normal map (the rotation taking the normal to the perturbed one). The result is
// (radiance RGB, coverage): coverage 1 on geometry, 0 on the background, where the radiance is
// the environment seen along the ray (the prefiltered map's base level, nearest texel, at
// R_y(phi) d, times the intensity) or black.
#pragma once

#include <cstdint>

#include <glm/vec4.hpp>

#include "runtime/cpu/kernel_data.h"
#include "runtime/cpu/surface_kernel.h"
#include "runtime/cpu/triple_kernel.h"

namespace trillium::cpu {

// One sample of the target: id = triangle + 1, or 0 for the background; next_ids: the ids of the
// samples across and down from it (evaluator.h next_sample_ids), which its footprint reads.
glm::vec4 shade_sample(const KernelData& k, uint32_t id, uint32_t x, uint32_t y_down,
                       const glm::uvec2& next_ids);

}  // namespace trillium::cpu
