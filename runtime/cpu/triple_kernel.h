// The shading integrals of one sample, on the CPU: the same functions as
// shaders/render/render_triple.glsl (see its header for what they compute), with the same float
// operations in the same order.
#pragma once

#include <glm/vec3.hpp>

#include "runtime/cpu/kernel_data.h"
#include "runtime/cpu/surface_kernel.h"

namespace trillium::cpu {

// B before the intensity, per mode.
glm::vec3 shade_wavelet(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                        const RhoBlend& rho);
glm::vec3 shade_paper(const KernelData& k, const SurfaceSample& s, const TexelBlend& tx,
                      const RhoBlend& rho);

}  // namespace trillium::cpu
