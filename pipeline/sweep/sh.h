// Spherical-harmonic PRT (Sloan, Kautz and Snyder 2002), the baseline of `trillium sweep`:
// diffuse transfer per pixel, the environment projected onto the same basis, shading as a dot
// product.
//
// Basis: real, orthonormal spherical harmonics Y_lm over S^2 with +Y as the pole
// (cos theta = y, phi = atan2(z, x)), l < order, m = -l..l, stored at index l^2 + l + m, so an
// order-n vector has n^2 entries and truncating an order-8 vector to its first n^2 entries is the
// order-n projection.
//   Y_l0 = K_l0 P_l(cos theta),  Y_lm = sqrt2 K_lm P_l^m cos(m phi),  Y_l-m = sqrt2 K_lm P_l^m
//   sin(m phi) (m > 0), K_lm = sqrt((2l + 1) / 4pi * (l - m)! / (l + m)!), P_l^m without the
//   Condon-Shortley phase.
//
// Transfer at a surface point with shading normal n (diffuse, Lambert):
//   T_lm = integral V(w) max(n.w, 0) / pi Y_lm(w) dw    (times the albedo at shading time)
// estimated with rays_per_side^2 stratified, jittered cosine-weighted directions (Malley), whose
// estimator is the plain mean of V Y_lm. Rays below the geometric plane count as occluded (as
// the reference's light samples). With V = 1 it is the unshadowed transfer, i.e. image-based
// lighting by an SH-prefiltered (irradiance) environment (Ramamoorthi and Hanrahan 2001).
//
// Environment: constant c -> c sqrt(4 pi) on Y_00; a sun cone (radius r, radiance s, axis a) ->
// exactly s * 2 pi sqrt(4 pi / (2l+1)) K_l0 int_{cos r}^1 P_l(t) dt * Y_lm(a) (zonal cap,
// rotated); a map -> the sum over texels of radiance x exact texel solid angle x Y_lm at the
// texel centre (rotation and intensity applied as format/conventions/environment_mapping.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "format/image/image.h"
#include "pipeline/brdf/brdf.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/reference/lighting.h"

namespace trillium::sweep {

inline constexpr int kMaxShOrder = 8;

// out[0 .. order^2): Y_lm(d), d unit. order in 1..kMaxShOrder.
void sh_eval(int order, const glm::dvec3& d, double* out);

// The projection of the scene's environment (every part present) onto order-`order` SH, RGB.
std::vector<glm::dvec3> project_environment(const scene::Environment& env,
                                            const reference::Lighting& lighting, int order);

// Transfer (order^2 values, no albedo) at a point. offset: the ray-origin offset along ng.
void transfer_at(const pipeline::EmbreeScene& tracer, const glm::dvec3& position,
                 const glm::dvec3& shading_normal, const glm::dvec3& geometric_normal,
                 double offset, int order, int rays_per_side, bool shadows, uint64_t seed,
                 double* out);

// Per-pixel transfer of a whole image (the primary hit through each pixel centre, the camera
// convention of format/conventions/camera.h).
struct TransferImage {
  int width = 0, height = 0, order = 0;
  std::vector<uint8_t> hit;           // per pixel
  std::vector<glm::vec3> albedo;      // per pixel: the diffuse albedo at the hit
  std::vector<glm::vec3> background;  // per pixel: the lighting seen where there is no hit
  std::vector<float> transfer;        // per pixel, order^2 values
  bool diffuse_only = false;          // some hit material has a non-diffuse part (dropped)
  double seconds = 0.0;               // wall time of the computation
};
struct TransferOptions {
  int width = 0, height = 0;  // 0: the scene's
  int order = kMaxShOrder;
  int rays_per_side = 16;
  bool shadows = true;
  int threads = 0;
};
TransferImage compute_transfer(const pipeline::LoadedScene& scene,
                               const reference::Lighting& lighting, const TransferOptions& o);

// The diffuse albedo the baseline uses: Lambert albedo, metallic-roughness base colour x (1 -
// metallic), Phong kd. *diffuse_only is set when the BRDF has more than that.
glm::dvec3 diffuse_albedo(const brdf::Brdf& b, bool* diffuse_only);

// Shades with the first order^2 coefficients (order <= t.order): RGBA, A = hit.
image::Image shade(const TransferImage& t, const std::vector<glm::dvec3>& light, int order);

}  // namespace trillium::sweep
