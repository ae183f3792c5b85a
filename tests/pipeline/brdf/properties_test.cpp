// Pointwise properties of every BRDF: reciprocity, finiteness at extreme roughness and grazing
// views, the lobe decomposition of metallic-roughness, and agreement of the glTF form with an
// independent transcription of the specification's formulas.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "pipeline/brdf/brdf.h"
#include "pipeline/brdf/ggx.h"
#include "pipeline/brdf/metallic_roughness.h"
#include "pipeline/brdf/mr_lobes.h"
#include "pipeline/brdf/warp.h"
#include "tests/pipeline/brdf/models.h"
#include "tests/pipeline/brdf/statistics.h"

namespace trillium::testing {
namespace {

// Directions over the upper hemisphere including near-grazing ones.
std::vector<glm::dvec3> test_directions() {
  std::vector<glm::dvec3> d;
  for (double t : {0.0, 1.0, 15.0, 30.0, 45.0, 60.0, 75.0, 85.0, 89.0, 89.9, 89.99})
    for (double p : {0.0, 0.7, 2.0, 3.1, 4.5}) d.push_back(view_direction(t, p));
  return d;
}

TEST(BrdfProperties, ReciprocityToRounding) {
  const auto models = all_models({0.01, 0.02, 0.1, 0.3, 0.6, 1.0});
  const auto dirs = test_directions();
  for (const ModelCase& m : models) {
    for (const glm::dvec3& a : dirs) {
      for (const glm::dvec3& b : dirs) {
        const glm::dvec3 f = m.eval(a, b), g = m.eval(b, a);
        for (int c = 0; c < 3; ++c) {
          const double scale = std::max({1.0, std::abs(f[c]), std::abs(g[c])});
          ASSERT_LE(std::abs(f[c] - g[c]), 1e-12 * scale)
              << m.name << " wo=(" << a.x << "," << a.y << "," << a.z << ") wi=(" << b.x << ","
              << b.y << "," << b.z << ")";
        }
      }
    }
  }
}

TEST(BrdfProperties, FiniteAtExtremes) {
  // Roughness 0.01, 0.02 and 1.0; views and lights up to 89.9 degrees and the mirror direction.
  const auto models = all_models({0.0, 0.01, 0.02, 1.0});
  auto dirs = test_directions();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const ModelCase& m : models) {
    for (const glm::dvec3& wo : dirs) {
      std::vector<glm::dvec3> wis = dirs;
      wis.push_back(brdf::reflect_z(wo));
      for (const glm::dvec3& wi : wis) {
        const glm::dvec3 f = m.eval(wo, wi);
        const double p = m.pdf(wo, wi);
        ASSERT_TRUE(std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.z) &&
                    std::isfinite(p))
            << m.name << " wo.z=" << wo.z << " wi.z=" << wi.z;
        ASSERT_GE(std::min({f.x, f.y, f.z, p}), 0.0) << m.name;
      }
      for (int i = 0; i < 200; ++i) {
        const brdf::Sample s = m.sample(wo, u(rng), {u(rng), u(rng)});
        if (s.pdf <= 0.0) continue;
        ASSERT_TRUE(std::isfinite(s.pdf) && std::isfinite(s.wi.x) && std::isfinite(s.wi.y) &&
                    std::isfinite(s.wi.z))
            << m.name;
        ASSERT_NEAR(glm::length(s.wi), 1.0, 1e-12) << m.name;
        const glm::dvec3 f = m.eval(wo, s.wi);
        ASSERT_TRUE(std::isfinite(f.x / s.pdf)) << m.name;
      }
    }
  }
}

// Each sampling density integrates to 1 over the sphere (the part below the horizon is the
// probability of a sample the BRDF gives zero), by adaptive quadrature split at the lobe's peak
// and along cos theta = -wo.z, where the visible-normal density jumps.
TEST(BrdfProperties, PdfIntegratesToOneOverTheSphere) {
  for (const ModelCase& m : all_models({0.02, 0.3, 1.0})) {
    for (double v : {0.0, 60.0, 89.9}) {
      const glm::dvec3 wo = view_direction(v);
      std::vector<glm::dvec3> peaks;
      if (m.has_specular_peak) peaks.push_back(brdf::reflect_z(wo));
      const double total = integrate_sphere([&](const glm::dvec3& wi) { return m.pdf(wo, wi); },
                                            peaks, -1.0, 4, 8, 1e-8, {-wo.z});
      EXPECT_NEAR(total, 1.0, 1e-5) << m.name << " at " << v << " deg";
    }
  }
}

TEST(BrdfProperties, ZeroBelowTheHorizon) {
  for (const ModelCase& m : all_models({0.3})) {
    const glm::dvec3 up = view_direction(30.0), down{0.3, 0.1, -0.9};
    EXPECT_EQ(m.eval(up, glm::normalize(down)), glm::dvec3(0.0)) << m.name;
    EXPECT_EQ(m.eval(glm::normalize(down), up), glm::dvec3(0.0)) << m.name;
    EXPECT_EQ(m.pdf(glm::normalize(down), up), 0.0) << m.name;
  }
}

// The lobe decomposition sum_k w_k P_k reproduces the full BRDF to 1e-12 (relative to the
// value, at least absolute 1e-12), for random colours, metallic factors, roughnesses and
// directions, and so does the two-lobe uniform form.
TEST(MrLobes, DecompositionIsExact) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const glm::dvec3 b{u(rng), u(rng), u(rng)};
    const double m = i % 7 == 0 ? 0.0 : (i % 7 == 1 ? 1.0 : u(rng));
    const double r = i % 5 == 0 ? 0.02 : (i % 5 == 1 ? 1.0 : u(rng));
    const glm::dvec3 wo = brdf::square_to_cosine_hemisphere({u(rng), u(rng)});
    const glm::dvec3 wi =
        i % 3 == 0 ? brdf::reflect_z(wo) : brdf::square_to_cosine_hemisphere({u(rng), u(rng)});
    const glm::dvec3 full = brdf::MetallicRoughness(b, m, r).eval(wo, wi);
    const auto w = brdf::mr_lobe_weights(b, m);
    glm::dvec3 sum(0.0);
    for (int k = 0; k < brdf::kMrLobeCount; ++k)
      sum += w[k] * brdf::MrLobeBrdf(brdf::kMrLobes[k], r).eval(wo, wi);
    const glm::dvec3 two = brdf::UniformMrLobes(m, r).eval(b, wo, wi);
    for (int c = 0; c < 3; ++c) {
      const double scale = std::max(1.0, std::abs(full[c]));
      worst = std::max(worst, std::abs(sum[c] - full[c]) / scale);
      worst = std::max(worst, std::abs(two[c] - full[c]) / scale);
    }
  }
  EXPECT_LE(worst, 1e-12);
}

TEST(MrLobes, StableNames) {
  EXPECT_EQ(brdf::mr_lobe_name(brdf::MrLobe::kDiffuse), "mr-diffuse");
  EXPECT_EQ(brdf::mr_lobe_name(brdf::MrLobe::kDielectricSpecular), "mr-dielectric-specular");
  EXPECT_EQ(brdf::mr_lobe_name(brdf::MrLobe::kMetalSchlick), "mr-metal-schlick");
  EXPECT_EQ(brdf::mr_lobe_name(brdf::MrLobe::kMetalBase), "mr-metal-base");
  for (brdf::MrLobe l : brdf::kMrLobes) EXPECT_EQ(brdf::parse_mr_lobe(brdf::mr_lobe_name(l)), l);
  EXPECT_FALSE(brdf::parse_mr_lobe("mr-specular").has_value());
}

// An independent transcription of glTF 2.0 Appendix B in world-space dot products, the
// way the specification writes it (N, V, L, H), to catch a slip in the local-frame code.
glm::dvec3 gltf_reference(const glm::dvec3& b, double metallic, double roughness,
                          const glm::dvec3& N, const glm::dvec3& V, const glm::dvec3& L) {
  const double a = roughness * roughness, a2 = a * a;
  const glm::dvec3 H = glm::normalize(V + L);
  const double NdotL = glm::dot(N, L), NdotV = glm::dot(N, V), NdotH = glm::dot(N, H);
  const double VdotH = glm::dot(V, H);
  const double d = NdotH * NdotH * (a2 - 1.0) + 1.0;
  const double D = a2 / (brdf::kPi * d * d);
  const double Vis = 0.5 / (NdotL * std::sqrt(NdotV * NdotV * (1.0 - a2) + a2) +
                            NdotV * std::sqrt(NdotL * NdotL * (1.0 - a2) + a2));
  const double specular = Vis * D;
  const glm::dvec3 diffuse = b / brdf::kPi;
  const double fw = std::pow(1.0 - std::abs(VdotH), 5.0);
  const glm::dvec3 metal = specular * (b + (glm::dvec3(1.0) - b) * fw);
  const double fr = 0.04 + 0.96 * fw;
  const glm::dvec3 dielectric = (1.0 - fr) * diffuse + glm::dvec3(fr * specular);
  return (1.0 - metallic) * dielectric + metallic * metal;
}

TEST(MetallicRoughness, MatchesTheSpecificationFormulas) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A tilted frame, so the local-frame code is compared in a different coordinate system.
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.3, 0.8, -0.2));
  const glm::dvec3 t = glm::normalize(glm::cross(n, glm::dvec3(0, 0, 1)));
  const glm::dvec3 bt = glm::cross(n, t);
  for (int i = 0; i < 5000; ++i) {
    const glm::dvec3 b{u(rng), u(rng), u(rng)};
    const double m = u(rng), r = 0.05 + 0.95 * u(rng);
    const glm::dvec3 wo = brdf::square_to_cosine_hemisphere({u(rng), u(rng)});
    const glm::dvec3 wi = brdf::square_to_cosine_hemisphere({u(rng), u(rng)});
    if (wo.z < 1e-3 || wi.z < 1e-3) continue;
    const glm::dvec3 V = wo.x * t + wo.y * bt + wo.z * n, L = wi.x * t + wi.y * bt + wi.z * n;
    const glm::dvec3 ref = gltf_reference(b, m, r, n, V, L);
    const glm::dvec3 got = brdf::MetallicRoughness(b, m, r).eval(wo, wi);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[c], ref[c], 1e-9 * std::max(1.0, ref[c]));
  }
}

// The height-correlated Vis equals G2 / (4 |wo.z| |wi.z|) with G2 = 1 / (1 + Lambda_o +
// Lambda_i) (the two forms are computed independently).
TEST(Ggx, VisIsHeightCorrelatedSmith) {
  for (double r : {0.02, 0.3, 1.0}) {
    const brdf::Ggx g(brdf::alpha_from_roughness(r));
    for (const glm::dvec3& wo : test_directions())
      for (const glm::dvec3& wi : test_directions()) {
        const double a = g.vis(wo, wi), b = g.G2(wo, wi) / (4.0 * wo.z * wi.z);
        ASSERT_NEAR(a, b, 1e-12 * std::max(1.0, b));
      }
  }
}

TEST(Brdf, VariantForwardsToTheModel) {
  const glm::dvec3 wo = view_direction(30.0), wi = view_direction(50.0, 2.0);
  const auto mr = brdf::Brdf::metallic_roughness(glm::dvec3(0.5, 0.6, 0.7), 0.4, 0.35);
  EXPECT_EQ(mr.eval(wo, wi),
            brdf::MetallicRoughness(glm::dvec3(0.5, 0.6, 0.7), 0.4, 0.35).eval(wo, wi));
  const auto l = brdf::Brdf::lambert(glm::dvec3(0.25));
  EXPECT_DOUBLE_EQ(l.eval(wo, wi).x, 0.25 / brdf::kPi);
  EXPECT_DOUBLE_EQ(l.pdf(wo, wi), wi.z / brdf::kPi);
}

}  // namespace
}  // namespace trillium::testing
