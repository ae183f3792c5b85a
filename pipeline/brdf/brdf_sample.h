// What every BRDF of pipeline/brdf shares: the local frame, the sample record, and the
// contract of eval / sample / pdf.
//
// Frame: the local shading frame of format/conventions/local_frame.h, +Z the (shading) normal.
// wo (towards the viewer) and wi (towards the light) are unit vectors pointing away from the
// surface; cos(theta) of a direction is its z. The BRDFs here are isotropic, so any tangent works.
//
// Contract of each model or lobe X:
//   X.eval(wo, wi)  f_r in 1/sr, without the cosine; zero unless wo.z > 0 and wi.z > 0.
//   X.sample(wo, u_lobe, u)  one direction drawn from the model's sampling density, from the
//       uniforms u_lobe (chooses the lobe of a mixture; ignored by single-lobe models) and
//       u = (u1, u2), all in [0, 1). The returned direction may lie below the horizon
//       (wi.z <= 0: visible-normal sampling can produce those); it then carries f_r = 0 and the
//       caller drops it. pdf == 0 marks "no sample" (e.g. wo.z <= 0).
//   X.pdf(wo, wi)  the density of sample() per unit solid angle over the whole sphere, so it
//       integrates to exactly 1 over the sphere whenever wo.z > 0 (0 otherwise).
#pragma once

#include <glm/vec3.hpp>

namespace trillium::brdf {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 1.0 / kPi;

struct Sample {
  glm::dvec3 wi{0.0, 0.0, 1.0};
  double pdf = 0.0;  // density of wi per steradian; 0: no sample
  bool valid() const { return pdf > 0.0 && wi.z > 0.0; }
};

// Mirror reflection of w about the local normal +Z.
inline glm::dvec3 reflect_z(const glm::dvec3& w) {
  return {-w.x, -w.y, w.z};
}

// Mean of the three channels: the scalar the mixtures choose lobes by.
inline double channel_mean(const glm::dvec3& c) {
  return (c.x + c.y + c.z) / 3.0;
}

}  // namespace trillium::brdf
