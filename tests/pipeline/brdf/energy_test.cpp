// White-furnace energy tests: the directional albedo a(wo) = int f_r(wo, wi) cos(theta_i) d wi
// of every model, by adaptive quadrature over the hemisphere (split at the specular peak, so
// even roughness 0.01 is resolved), cross-checked against the importance-sampling estimate
// mean(f cos / pdf) of the model's own sampler.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "tests/pipeline/brdf/models.h"
#include "tests/pipeline/brdf/statistics.h"

namespace trillium::testing {
namespace {

const std::vector<double> kViewsDeg = {0, 10, 20, 30, 40, 50, 60, 70, 80, 85, 89, 89.9};

// Albedo of channel c by quadrature over the upper hemisphere in 2 x 4 cells; the adaptive
// rule's error estimate is kept below 1e-7 in all (measured agreement with the sampled
// estimate: ~1e-6 at worst, for the narrowest lobes at grazing views).
double albedo(const ModelCase& m, const glm::dvec3& wo, int c) {
  std::vector<glm::dvec3> peaks;
  if (m.has_specular_peak) peaks.push_back(brdf::reflect_z(wo));
  return integrate_sphere([&](const glm::dvec3& wi) { return m.eval(wo, wi)[c] * wi.z; }, peaks,
                          0.0, 2, 4, 1.25e-8);
}

bool coloured(const ModelCase& m) {
  return m.name.find("(0.9") != std::string::npos;
}

// Importance-sampled estimate and its standard error.
std::pair<double, double> albedo_mc(const ModelCase& m, const glm::dvec3& wo, int c, int n,
                                    uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&rng] { return double(rng() >> 11) * 0x1.0p-53; };
  double s = 0.0, s2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const brdf::Sample smp = m.sample(wo, u(), {u(), u()});
    double w = 0.0;
    if (smp.valid()) w = m.eval(wo, smp.wi)[c] * smp.wi.z / smp.pdf;
    s += w;
    s2 += w * w;
  }
  const double mean = s / n;
  return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / n)};
}

TEST(WhiteFurnace, LambertAlbedoOneReflectsOne) {
  ModelCase m = all_models({})[0];
  ASSERT_EQ(m.name, "lambert");
  for (double v : kViewsDeg) {
    const glm::dvec3 wo = view_direction(v);
    EXPECT_NEAR(albedo(m, wo, 0), 1.0, 1e-3) << v;
    // Cosine sampling makes every sample weigh exactly the albedo.
    const auto [mc, se] = albedo_mc(m, wo, 0, 1000, 3);
    EXPECT_NEAR(mc, 1.0, 1e-12) << v;
    EXPECT_NEAR(se, 0.0, 1e-9);
  }
}

// Energy conservation over a grid of views, roughnesses and parameters: every model but the
// specification's dielectric (see metallic_roughness.h) reflects at most what it receives; a
// white metal loses energy to single scattering only (albedo <= 1, approaching 1 when smooth).
TEST(WhiteFurnace, NoModelExceedsOne) {
  const auto models = all_models({0.01, 0.02, 0.1, 0.3, 0.6, 1.0});
  double worst = 0.0;
  std::string worst_at;
  for (const ModelCase& m : models) {
    if (!m.energy_conserving) continue;
    for (double v : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0, 89.9}) {
      const double a = albedo(m, view_direction(v), 0);
      if (a > worst) worst = a, worst_at = m.name + " at " + std::to_string(v);
      ASSERT_LE(a, 1.0 + 1e-6) << m.name << " at " << v << " deg";
      ASSERT_GE(a, 0.0);
    }
  }
  std::printf("largest albedo of the energy-conserving models: %.7f (%s)\n", worst,
              worst_at.c_str());
}

// A smooth white metal at normal incidence reflects almost everything (the GGX lobe's
// single-scattering loss vanishes as alpha -> 0). At alpha = 1, D = 1/pi and, seen from the
// normal, G2 = 2 mu / (1 + mu), so f_r = 1 / (2 pi (1 + mu)) and the albedo is exactly
// int_0^1 mu / (1 + mu) d mu = 1 - ln 2.
TEST(WhiteFurnace, WhiteMetalLosesOnlySingleScatteringEnergy) {
  ModelCase ms, mr;
  for (const ModelCase& m : all_models({0.02, 1.0})) {
    if (m.name == "mr(b=1,m=1,r=0.02)") ms = m;
    if (m.name == "mr(b=1,m=1,r=1)") mr = m;
  }
  ASSERT_TRUE(ms.eval && mr.eval);
  EXPECT_NEAR(albedo(ms, view_direction(0), 0), 1.0, 1e-4);
  const double a_rough = albedo(mr, view_direction(0), 0);
  EXPECT_NEAR(a_rough, 1.0 - std::log(2.0), 1e-6);
}

// The quadrature and the sampler's estimate agree within 5 standard errors for every model at a
// sweep of views: checks eval, sample and pdf together.
TEST(WhiteFurnace, QuadratureMatchesImportanceSampling) {
  const auto models = all_models({0.02, 0.3, 1.0});
  int idx = 0;
  for (const ModelCase& m : models) {
    for (double v : {0.0, 45.0, 80.0, 89.9}) {
      const glm::dvec3 wo = view_direction(v);
      for (int c = 0; c < (coloured(m) ? 3 : 1); ++c) {
        const double q = albedo(m, wo, c);
        const auto [mc, se] = albedo_mc(m, wo, c, 20000, 100 + idx++);
        EXPECT_NEAR(mc, q, 5.0 * se + 1e-5) << m.name << " at " << v << " channel " << c;
      }
    }
  }
}

// The Appendix B dielectric is not energy conserving at grazing views (its diffuse term keeps
// 1 - F_d of each direction pair's half vector while the specular lobe already reflects most
// light): the albedo table is printed, and the albedo must stay <= 1 up to 40 degrees from
// the normal, for every roughness (it first exceeds 1 at 50 degrees, by 0.3% when smooth).
TEST(WhiteFurnace, SpecificationDielectricAlbedo) {
  const std::vector<double> rough = {0.01, 0.02, 0.1, 0.3, 0.5, 1.0};
  std::printf("glTF dielectric, base colour 1: directional albedo\n view  ");
  for (double r : rough) std::printf("  r=%-5.2f", r);
  std::printf("\n");
  std::vector<ModelCase> d;
  for (double r : rough)
    for (const ModelCase& m : all_models({r}))
      if (m.name.rfind("mr(b=1,m=0,", 0) == 0) d.push_back(m);
  ASSERT_EQ(d.size(), rough.size());
  for (double v : kViewsDeg) {
    std::printf("%5.1f ", v);
    for (size_t i = 0; i < rough.size(); ++i) {
      const double a = albedo(d[i], view_direction(v), 0);
      std::printf("  %7.4f", a);
      if (v <= 40.0) {
        EXPECT_LE(a, 1.0 + 1e-6) << "r=" << rough[i] << " view " << v;
      }
    }
    std::printf("\n");
  }
}

// At alpha = 1 seen from the normal the dielectric's albedo is a 1-D integral: with
// mu = cos(theta_i), wo.h = sqrt((1 + mu) / 2) and D Vis = 1 / (2 pi (1 + mu)),
//   a = int_0^1 2 mu [(1 - F_d) + F_d / (2 (1 + mu))] d mu.
TEST(WhiteFurnace, DielectricAtRoughnessOneMatchesOneDimensionalIntegral) {
  ModelCase d;
  for (const ModelCase& m : all_models({1.0}))
    if (m.name == "mr(b=1,m=0,r=1)") d = m;
  ASSERT_TRUE(d.eval);
  const double expected = adaptive_simpson(
      [](double mu) {
        const double fd = 0.04 + 0.96 * std::pow(1.0 - std::sqrt(0.5 * (1.0 + mu)), 5.0);
        return 2.0 * mu * ((1.0 - fd) + fd / (2.0 * (1.0 + mu)));
      },
      0.0, 1.0, 1e-12);
  EXPECT_NEAR(albedo(d, view_direction(0.0), 0), expected, 1e-6);
  std::printf("dielectric, roughness 1, normal view: albedo %.6f (1-D integral %.6f)\n",
              albedo(d, view_direction(0.0), 0), expected);
}

}  // namespace
}  // namespace trillium::testing
