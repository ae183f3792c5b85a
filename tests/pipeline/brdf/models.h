// The BRDF configurations the tests sweep (every model and lobe, several views and
// roughnesses), wrapped behind one interface so each property test runs over all of them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/brdf/brdf_sample.h"

namespace trillium::testing {

struct ModelCase {
  std::string name;  // e.g. "mr(b=1,m=0.5,r=0.3)"
  // f_r as RGB (scalar lobes repeat their value in every channel).
  std::function<glm::dvec3(const glm::dvec3& wo, const glm::dvec3& wi)> eval;
  std::function<brdf::Sample(const glm::dvec3& wo, double u_lobe, const glm::dvec2& u)> sample;
  std::function<double(const glm::dvec3& wo, const glm::dvec3& wi)> pdf;
  // The direction the lobe peaks at for a view, if any (reflect(wo) for specular lobes).
  bool has_specular_peak = false;
  // Angular radius (radians) holding nearly all of the specular lobe; 0 when wide or absent.
  double lobe_radius = 0.0;
  // Largest directional albedo the model may reach (1 for the energy-conserving ones).
  bool energy_conserving = true;
};

// Every model and lobe at the given roughnesses (Phong exponents derived from them).
std::vector<ModelCase> all_models(const std::vector<double>& roughnesses);

// A unit view at polar angle theta_deg and azimuth phi (radians).
glm::dvec3 view_direction(double theta_deg, double phi = 0.3);

}  // namespace trillium::testing
