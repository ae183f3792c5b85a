// Chi-square goodness-of-fit tests of every BRDF sampling routine: samples binned over
// (cos theta, phi) of the whole sphere (20 x 40 bins), expected counts from the routine's pdf
// integrated over each bin by adaptive quadrature split at the lobe's peak, bins expected
// below 5 pooled; narrow lobes binned a second time over a (cos theta, phi) window around the
// lobe. Views at 0, 40, 70 and 89.9 degrees, roughness 0.02, 0.3 and 1.0.
// Rejection: the family of all these tests rejects a correct sampler with probability 1%
// (Sidak-corrected per test). The samplers are seeded, so the outcome is reproducible; a
// deliberately wrong density is shown to be rejected.
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "pipeline/brdf/ggx.h"
#include "pipeline/brdf/phong.h"
#include "tests/pipeline/brdf/models.h"
#include "tests/pipeline/brdf/statistics.h"

namespace trillium::testing {
namespace {

const std::vector<double> kRoughness = {0.02, 0.3, 1.0};
const std::vector<double> kViewsDeg = {0.0, 40.0, 70.0, 89.9};

const std::vector<ModelCase>& models() {
  static const std::vector<ModelCase> m = all_models(kRoughness);
  return m;
}

double per_test_significance() {
  // Two binnings per case at most (the whole sphere, and a window around a narrow lobe).
  return sidak_significance(0.01, int(2 * models().size() * kViewsDeg.size()));
}

DirectionSampler sampler_for(const ModelCase& m, const glm::dvec3& wo) {
  DirectionSampler s;
  s.sample = [&m, wo](double a, double b, double c) {
    const brdf::Sample r = m.sample(wo, a, {b, c});
    return std::make_pair(r.wi, r.pdf);
  };
  s.pdf = [&m, wo](const glm::dvec3& wi) { return m.pdf(wo, wi); };
  if (m.has_specular_peak) s.peaks.push_back(brdf::reflect_z(wo));
  s.cos_lines = {-wo.z};
  return s;
}

class SamplingChi2 : public ::testing::TestWithParam<size_t> {};

TEST_P(SamplingChi2, MatchesPdfAtEveryView) {
  const ModelCase& m = models()[GetParam()];
  const double alpha = per_test_significance();
  for (double view : kViewsDeg) {
    SCOPED_TRACE(m.name + " at " + std::to_string(view) + " deg");
    Chi2Options o;
    o.seed = 1000 + GetParam() * 17 + uint64_t(view * 10);
    const Chi2Result r = chi2_test(sampler_for(m, view_direction(view)), o);
    std::printf("%-36s view %5.1f: %s\n", m.name.c_str(), view, r.summary.c_str());
    EXPECT_GT(r.p_value, alpha) << r.summary;
    EXPECT_GT(r.pooled_p_value, alpha) << r.summary;
    // The density the sampler reports is the one pdf() evaluates.
    EXPECT_LT(r.worst_pdf_mismatch, 1e-8) << r.summary;
    // Full-sphere densities integrate to 1 (the quadrature tolerance is 1e-8 per bin).
    EXPECT_NEAR(r.density_integral, 1.0, 1e-5) << r.summary;
    // Narrow lobes fill few whole-sphere bins: bin again over a (cos theta, phi) window
    // around the lobe, where the same 20 x 40 bins resolve its shape.
    if (m.lobe_radius > 0.0 && m.lobe_radius < 0.3) {
      const glm::dvec3 wo = view_direction(view);
      const Chi2Result z =
          chi2_test(sampler_for(m, wo), window_around(brdf::reflect_z(wo), m.lobe_radius, o));
      std::printf("%-36s view %5.1f, lobe window: %s\n", m.name.c_str(), view, z.summary.c_str());
      EXPECT_GT(z.p_value, alpha) << z.summary;
      EXPECT_GT(z.pooled_p_value, alpha) << z.summary;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, SamplingChi2, ::testing::Range(size_t(0), models().size()),
                         [](const ::testing::TestParamInfo<size_t>& info) {
                           std::string n = models()[info.param].name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return std::to_string(info.param) + "_" + n;
                         });

// A sampler tested against another density, as a sampler with a wrong pdf would be.
Chi2Result chi2_of_mismatch(const std::function<brdf::Sample(double, const glm::dvec2&)>& sample,
                            const std::function<double(const glm::dvec3&)>& pdf,
                            const glm::dvec3& wo) {
  DirectionSampler s;
  s.sample = [&](double a, double b, double c) {
    const brdf::Sample r = sample(a, {b, c});
    return std::make_pair(r.wi, r.pdf);
  };
  s.pdf = pdf;
  s.peaks.push_back(brdf::reflect_z(wo));
  s.cos_lines = {-wo.z};
  return chi2_test(s, {});
}

// The test has power: a density 20% too wide in alpha, or a Phong exponent off by 2, is
// rejected at the same significance.
TEST(SamplingChi2, RejectsWrongDensities) {
  const glm::dvec3 wo = view_direction(40.0);
  const brdf::Ggx g(0.09), g_wrong(0.108);
  const Chi2Result rg =
      chi2_of_mismatch([&](double, const glm::dvec2& u) { return g.sample(wo, u); },
                       [&](const glm::dvec3& wi) { return g_wrong.pdf(wo, wi); }, wo);
  EXPECT_LT(std::min(rg.p_value, rg.pooled_p_value), per_test_significance()) << rg.summary;
  const brdf::Phong p(glm::dvec3(0.0), glm::dvec3(1.0), 20.0),
      p_wrong(glm::dvec3(0.0), glm::dvec3(1.0), 22.0);
  const Chi2Result rp =
      chi2_of_mismatch([&](double a, const glm::dvec2& u) { return p.sample(wo, a, u); },
                       [&](const glm::dvec3& wi) { return p_wrong.pdf(wo, wi); }, wo);
  EXPECT_LT(std::min(rp.p_value, rp.pooled_p_value), per_test_significance()) << rp.summary;
}

}  // namespace
}  // namespace trillium::testing
