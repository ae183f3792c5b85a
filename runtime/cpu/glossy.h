// The glossy occlusion form's exact side, mirrored line by line by
// shaders/render/render_glossy.glsl: a lobe with an analytic form (render_layout.h lobe model
// records, runtime/scene/lobe_models.h) evaluated at the sample's own view, and what it receives
// from the unoccluded light.
//
// A sliced BRDF blends the lobes of the four nearest sampled views, which smears a lobe narrower
// than the spacing of the view grid (a roughness-0.3 metal's lobe is about 10 degrees wide, the
// 8 x 8 grid's views 25 degrees apart). The occlusion form B = U - integral L O rho keeps the
// slices only where something occludes: U, what the lobe receives from the whole light, is
//   U = sum_s P_s P(d_s; wo) + integral R(wi) P(wi; wo) dwi,
// the sources exactly and the remainder R (contrast capped by the split) by N lobe-distributed
// samples: a fixed Fibonacci lattice drawn from the GGX visible normals and, for lobes with a
// diffuse part, the cosine, combined as one mixture density (every sample weighted by
// P / the mixture's pdf), each reading R's chain at the mip whose texels have the sample's share
// of the sphere, 1 / (N pdf) (filtered importance sampling, Krivanek and Colbert 2008). The
// lattice is the same at every sample, so there is no noise; what remains is the prefiltering's
// blur, below a lobe's width (docs/all-frequency-lighting.md, glossy).
#pragma once

#include <cstdint>
#include <span>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "runtime/cpu/light_tree.h"
#include "runtime/scene/lobe_models.h"

namespace trillium::cpu {

// A lobe model record pair, decoded: the form runtime/scene/lobe_models.h packed.
using LobeShape = runtime::AnalyticLobe;
LobeShape lobe_shape(std::span<const glm::uvec4> records, uint32_t models, uint32_t lobe);

// The GGX distribution of slope covariance S = a2 I + c, c = (xx, xy, yy) in the local tangent
// frame, at unit half vector h: 1 / (pi sqrt(det S) h.z^4 (1 + s^T S^-1 s)^2) with slope
// s = h.xy / h.z (the isotropic GGX a2 / (pi (|h.xy|^2 + a2 h.z^2)^2) when c is 0). Normalised,
// integral D h.z dh = 1, for any symmetric positive c.
float ggx_distribution(float a2, const glm::vec3& c, const glm::vec3& h);

// The view a lobe is evaluated at: unit, lifted to at most 89.9 degrees from the normal.
glm::vec3 lobe_view(const glm::vec3& view);

// P(wi; wo) = f cos(theta_i) in the local frame (unit vectors, wo from lobe_view). `spread` widens
// the GGX distribution, alpha^2 -> alpha^2 + spread, to what a light of that extent sees, and
// `footprint` (slope covariance xx, xy, yy; surface_kernel.h footprint_covariance) to what the
// sample's footprint sees: D's slope covariance alpha^2 I becomes (alpha^2 + spread) I + it.
// Masking widens by the footprint's mean slope variance, (xx + yy) / 2, and keeps alpha for the
// spread: a wide footprint otherwise gains energy at grazing directions.
float lobe_value(const LobeShape& p, const glm::vec3& wo, const glm::vec3& wi, float spread = 0.0f,
                 const glm::vec3& footprint = glm::vec3(0.0f));

// What the lobe receives from a source of `power` in map-frame direction d.xyz whose excess
// spreads by d.w (lighting::LightSource::spread): the lobe widened by it at d. A point would
// read a lobe narrower than the patch it stands for at one direction, a spike or nothing (a
// roughness-0.1 lobe is 3 degrees wide, a forest.exr source a 5-degree patch).
// `footprint` as lobe_value has it.
// `horizon` is V's normal in the local frame (SurfaceSample::visibility_normal): nothing arrives
// from below its plane.
glm::vec3 lobe_from_source(const LobeShape& p, const glm::mat3& rotation, const glm::vec3& wo,
                           const glm::vec4& d, const glm::vec3& power, const glm::vec3& footprint,
                           const glm::vec3& horizon);

// U's remainder part, the lobe-distributed quadrature of R (the light's stored units); U is this
// plus lobe_from_source() over every source, which the kernel computes once per source and shares
// with the sources' leaves.
// The lobe is widened by `footprint` there too, and the samples are drawn from the isotropic
// GGX of the widened trace, alpha^2 + xx + yy, which covers it.
glm::vec3 lobe_remainder(const LightView& l, const glm::mat3& rotation, const LobeShape& p,
                         const glm::vec3& wo, const glm::vec3& footprint, const glm::vec3& horizon);

}  // namespace trillium::cpu
