// Test-side numerics shared by the BRDF and reference tests: the regularised incomplete gamma
// function (chi-square and Poisson tails), adaptive quadrature, and the chi-square
// goodness-of-fit test of a direction sampler against its density.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace trillium::testing {

// Regularised lower and upper incomplete gamma functions P(a, x), Q(a, x) = 1 - P(a, x), a > 0.
double gamma_p(double a, double x);
double gamma_q(double a, double x);
// P(X >= k) for X ~ chi-square(dof) evaluated at x: Q(dof / 2, x / 2).
inline double chi2_survival(double x, double dof) {
  return gamma_q(0.5 * dof, 0.5 * x);
}
// P(X >= k) for X ~ Poisson(mean), k >= 1: P(k, mean).
inline double poisson_at_least(double k, double mean) {
  return k <= 0 ? 1.0 : gamma_p(k, mean);
}

// Adaptive Simpson quadrature of f over [a, b] to an absolute tolerance, at most max_depth
// bisections deep. Splitting points that should be interval ends (a peak) is the caller's job.
double adaptive_simpson(const std::function<double(double)>& f, double a, double b, double tol,
                        int max_depth = 40);

// Integral of f over the part of the sphere with cos(theta) in [cos_min, 1] (d omega = d cos d
// phi), as cos_bins x phi_bins cells each integrated adaptively (2-D, globally adaptive Simpson)
// and split at the peaks and along the lines cos(theta) = cos_lines (where f jumps).
double integrate_sphere(const std::function<double(const glm::dvec3&)>& f,
                        const std::vector<glm::dvec3>& peaks, double cos_min, int cos_bins,
                        int phi_bins, double tol_per_cell,
                        const std::vector<double>& cos_lines = {});

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on the Legendre recurrence).
void gauss_legendre(int n, std::vector<double>& nodes, std::vector<double>& weights);

// A direction sampler under test: given three uniforms returns a direction and the density it
// claims (pdf 0: no sample), and the density as a function of direction over the whole sphere.
struct DirectionSampler {
  std::function<std::pair<glm::dvec3, double>(double, double, double)> sample;
  std::function<double(const glm::dvec3&)> pdf;
  // Directions where the density peaks (a lobe's axis): the quadrature splits bins there.
  std::vector<glm::dvec3> peaks;
  // Constant-cos(theta) lines along which the density jumps (GGX: cos = -wo.z, where the half
  // vector crosses the horizon): the quadrature splits bins there too.
  std::vector<double> cos_lines;
};

struct Chi2Options {
  int cos_bins = 20;  // over cos(theta) in [cos_min, cos_max]
  int phi_bins = 40;  // over phi in [phi_min, phi_max]
  // The binned window; the rest of the sphere is one cell, expected 1 - (the window's
  // integral) by the density's normalisation. A window around a narrow lobe resolves it.
  double cos_min = -1.0, cos_max = 1.0;
  double phi_min = 0.0, phi_max = 6.283185307179586;
  int64_t samples = 400000;
  uint64_t seed = 1;
  double min_expected = 5.0;     // bins expected below this are pooled
  double quadrature_tol = 1e-8;  // absolute, per bin (in probability)
};

struct Chi2Result {
  double statistic = 0.0;
  int dof = 0;
  double p_value = 1.0;             // chi-square p-value of the binned counts
  double pooled_p_value = 1.0;      // Poisson tail of the pooled cell, when too small for chi^2
  double density_integral = 0.0;    // sum of the bin integrals (1 for a full-sphere density)
  int64_t outside = 0;              // samples outside the window
  int64_t no_sample = 0;            // samples with pdf 0
  double worst_pdf_mismatch = 0.0;  // max |claimed pdf / pdf(wi) - 1| over the samples
  std::string summary;
};

Chi2Result chi2_test(const DirectionSampler& s, const Chi2Options& o);

// A window of (cos theta, phi) around a lobe of angular radius `radius` (radians) about
// `axis`: the pole cap when the axis is within `radius` of +Z, else a patch around it.
Chi2Options window_around(const glm::dvec3& axis, double radius, Chi2Options o = {});

// Sidak-corrected per-test significance so that `tests` tests together reject a correct
// sampler with probability `overall`.
double sidak_significance(double overall, int tests);

}  // namespace trillium::testing
