// The glossy occlusion form's exact side (runtime/cpu/glossy.h, mirrored by
// shaders/render/render_glossy.glsl):
//
//   lobe       every lobe kind with an analytic form, through the lobe-model records the scene
//              packs (runtime/scene/lobe_models.h), evaluates to the bake's own lobe
//              (pipeline/slices/lobe_model.h, double precision) times the cosine, to float
//              rounding (1e-3 relative), at views up to 89.9 degrees and roughnesses 0.1 to 1
//   unoccluded what a lobe receives from the whole light (sources exactly, the remainder by the
//              256-sample filtered quadrature) against brute force over the stored map (every base
//              texel, 4 x 4 sub-points), for a metal of base colour 1 at roughness 0.1, 0.3 and
//              0.6, views of 0, 45 and 80 degrees and three rotations, under a 0.5-degree sun over
//              a sky, under forest.exr and under sunset.exr (blender-data's, a bright horizon
//              over a dark ground). The figure is the worst error per channel in units of
//              what the lobe receives from a constant light of the map's mean radiance (a dark
//              view of a bright map is judged by the light, not by its own small value). The
//              bounds are the worst measured (printed) rounded up by about a quarter: under the
//              sun 0.07 % / 0.05 % / 0.03 %, under sunset.exr 0.53 % / 0.43 % / 0.79 %, under
//              forest.exr 1.24 % / 1.07 % / 1.53 %, where
//              the map's texel-scale contrast (sky through leaves, up to the split's cap of 8 x
//              the mean) meets a fixed lattice (at 64 samples: 0.07 / 0.42 / 0.45 % and 3.7 /
//              3.6 / 2.2 %)
#include <cmath>
#include <cstdio>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <glm/gtc/quaternion.hpp>

#include "format/conventions/octahedral_map.h"
#include "pipeline/lighting/environment_source.h"
#include "pipeline/lighting/prefilter.h"
#include "pipeline/slices/lobe_model.h"
#include "runtime/cpu/glossy.h"
#include "runtime/cpu/kernel_data.h"
#include "runtime/cpu/surface_kernel.h"
#include "runtime/lighting/light_split.h"
#include "runtime/scene/lobe_models.h"

namespace trillium::cpu {
namespace {

constexpr double kFourPi = 12.566370614359172953850573533118;
constexpr double kPi = 3.14159265358979323846;

LobeShape packed_shape(const std::string& kind, double roughness, double metallic) {
  const runtime::AnalyticLobe a = runtime::analytic_lobe(kind, roughness, metallic);
  const std::array<glm::uvec4, 2> r = runtime::lobe_model_records(a);
  return lobe_shape(r, 0u, 0u);
}

pipeline::LobeModel bake_lobe(const std::string& kind, double roughness, double metallic) {
  if (kind == "mr-uniform-colored")
    return pipeline::LobeModel::mr_uniform(true, metallic, roughness);
  if (kind == "mr-uniform-white")
    return pipeline::LobeModel::mr_uniform(false, metallic, roughness);
  if (kind == "lambert") return pipeline::LobeModel::lambert();
  return pipeline::LobeModel::mr_term(*brdf::parse_mr_lobe(kind), roughness);
}

glm::dvec3 direction(double theta_deg, double phi_deg) {
  const double t = theta_deg * kPi / 180, p = phi_deg * kPi / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(GlossyLobe, AnalyticFormIsTheBakesLobe) {
  const std::vector<std::string> kinds = {
      "lambert",       "mr-diffuse",         "mr-dielectric-specular", "mr-metal-schlick",
      "mr-metal-base", "mr-uniform-colored", "mr-uniform-white"};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string& kind : kinds) {
    for (double roughness : {0.1, 0.3, 0.6, 1.0}) {
      const pipeline::LobeModel bake = bake_lobe(kind, roughness, 0.3);
      const LobeShape p = packed_shape(kind, roughness, 0.3);
      ASSERT_TRUE(p.known) << kind;
      double worst = 0;
      for (int k = 0; k < 2000; ++k) {
        const glm::dvec3 wo = direction(89.9 * std::sqrt(u(rng)), 360 * u(rng));
        // Half the light directions near the mirror direction, where the lobe is.
        glm::dvec3 wi = direction(90 * u(rng), 360 * u(rng));
        if (k % 2 == 0) {
          const glm::dvec3 r(-wo.x, -wo.y, wo.z);
          wi = glm::normalize(r + 0.3 * roughness * roughness *
                                      glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5));
          if (wi.z <= 0.01) continue;
        }
        const double want = bake.eval(wo, wi) * wi.z;
        const double got = lobe_value(p, lobe_view(glm::vec3(wo)), glm::vec3(wi));
        worst = std::max(worst, std::fabs(got - want) / std::max(want, 1e-3));
      }
      EXPECT_LT(worst, 1e-3) << kind << " at roughness " << roughness;
    }
  }
  EXPECT_FALSE(packed_shape("phong-specular", 0.5, 0.0).known);
  EXPECT_FALSE(runtime::analytic_lobe("mr-uniform-white", 0.3, std::nullopt).known)
      << "a uniform lobe needs its metallic factor";
}

lighting::OctahedralMipChain stored_chain(const pipeline::EnvironmentSource& env, int base) {
  pipeline::PrefilterOptions po;
  po.base_size = base;
  const format::PrefilteredEnvironment pe = pipeline::build_prefiltered(env, po);
  return lighting::OctahedralMipChain::from_half(int(pe.base_size), int(pe.mip_count), pe.texels);
}

// integral of L P over the sphere in the local frame of `rot`: every base texel of the stored
// map, 4 x 4 equal-area sub-points each.
glm::dvec3 brute_force(const lighting::OctahedralMipChain& chain, const LobeShape& p,
                       const glm::mat3& rot, const glm::vec3& wo,
                       const glm::vec3& horizon = glm::vec3(0.0f, 0.0f, 1.0f)) {
  const int n = chain.base_size(), s = 4;
  const double w = kFourPi / (double(n) * n * s * s);
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, n), glm::dvec3(0.0),
      [&](const tbb::blocked_range<int>& rows, glm::dvec3 sum) {
        for (int j = rows.begin(); j != rows.end(); ++j) {
          for (int i = 0; i < n; ++i) {
            const glm::dvec3 value(chain.level(0)[size_t(j) * size_t(n) + size_t(i)]);
            for (int b = 0; b < s; ++b) {
              for (int a = 0; a < s; ++a) {
                const glm::dvec2 uv((i + (a + 0.5) / s) / n, (j + (b + 0.5) / s) / n);
                const glm::vec3 d(conventions::octahedral_direction(uv));
                const glm::vec3 l(glm::dot(rot[0], d), glm::dot(rot[1], d), glm::dot(rot[2], d));
                if (glm::dot(l, horizon) <= 0.0f) continue;
                sum += value * (w * double(lobe_value(p, wo, l)));
              }
            }
          }
        }
        return sum;
      },
      [](const glm::dvec3& a, const glm::dvec3& b) { return a + b; });
}

// The lobe's directional albedo, integral of P over the sphere: the quadrature of brute_force()
// on a constant map.
double albedo(const LobeShape& p, const glm::vec3& wo) {
  const int n = 512;
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::vec3 d(
          conventions::octahedral_direction(glm::dvec2((i + 0.5) / n, (j + 0.5) / n)));
      sum += double(lobe_value(p, wo, d));
    }
  }
  return sum * kFourPi / (double(n) * n);
}

struct Case {
  std::string name;
  lighting::OctahedralMipChain chain;
};

std::vector<Case> environments() {
  std::vector<Case> v;
  pipeline::EnvironmentSource sun;
  sun.constant = glm::dvec3(0.3, 0.35, 0.4);
  pipeline::EnvironmentSource::Disk d;
  d.direction = glm::normalize(glm::dvec3(0.3, 0.8, 0.2));
  d.angular_radius = 0.5 * kPi / 180.0;
  d.radiance = glm::dvec3(3.0 / d.solid_angle());
  sun.sun = d;
  v.push_back({"sun 0.5 deg over a sky", stored_chain(sun, 256)});
  std::vector<std::string> warnings;
  pipeline::EnvironmentLoadOptions lo;
  lo.warnings = &warnings;
  const pipeline::EnvironmentSource forest = pipeline::load_environment_file(
      std::string(TRILLIUM_SOURCE_DIR) + "/tests/data/golden/bunny-forest/forest.exr", lo);
  v.push_back({"forest.exr", stored_chain(forest, 256)});
  const pipeline::EnvironmentSource sunset = pipeline::load_environment_file(
      std::string(TRILLIUM_SOURCE_DIR) + "/tests/data/golden/bunny-bumped-metal-sunset/sunset.exr",
      lo);
  v.push_back({"sunset.exr", stored_chain(sunset, 256)});
  return v;
}

// U's remainder part for the metal's two lobes (colored + white).
glm::vec3 remainder_part(const LightView& view, const LobeShape& colored, const LobeShape& white,
                         const glm::mat3& rot, const glm::vec3& wo, const glm::vec3& horizon) {
  return lobe_remainder(view, rot, colored, wo, glm::vec3(0.0f), horizon) +
         lobe_remainder(view, rot, white, wo, glm::vec3(0.0f), horizon);
}

// U of the metal's two lobes (colored + white) at view wo: the remainder's quadrature and every
// source, nothing from below `horizon`.
glm::vec3 metal_unoccluded(const LightView& view, std::span<const glm::vec4> packed,
                           const LobeShape& colored, const LobeShape& white, const glm::mat3& rot,
                           const glm::vec3& wo, const glm::vec3& horizon) {
  glm::vec3 u = remainder_part(view, colored, white, rot, wo, horizon);
  for (int i = 0; i < int(packed[0].w); ++i) {
    for (const LobeShape* p : {&colored, &white})
      u += lobe_from_source(*p, rot, wo, packed[size_t(1 + 2 * i)],
                            glm::vec3(packed[size_t(2 + 2 * i)]), glm::vec3(0.0f), horizon);
  }
  return u;
}

TEST(GlossyLobe, UnoccludedLightMatchesBruteForce) {
  const std::vector<Case> envs = environments();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  // Worst error by roughness 0.1, 0.3, 0.6 (see the header).
  const std::vector<double> roughnesses = {0.1, 0.3, 0.6};
  const std::vector<std::vector<double>> bounds = {
      {0.0009, 0.0007, 0.0004}, {0.016, 0.014, 0.019}, {0.007, 0.006, 0.010}};
  for (size_t k = 0; k < envs.size(); ++k) {
    const Case& e = envs[k];
    const lighting::SplitEnvironment split = lighting::split_environment(e.chain);
    const std::vector<glm::vec4> packed = split.packed();
    const LightView view{&split.remainder, packed, nullptr, nullptr};
    const glm::dvec3 mean = lighting::base_integral(e.chain) / kFourPi;
    for (size_t q = 0; q < roughnesses.size(); ++q) {
      const double roughness = roughnesses[q], bound = bounds[k][q];
      // A metal of base colour 1 (F = 1): its two uniform lobes, P4 + P3 = D Vis.
      const LobeShape colored = packed_shape("mr-uniform-colored", roughness, 1.0);
      const LobeShape white = packed_shape("mr-uniform-white", roughness, 1.0);
      double worst = 0;
      for (int r = 0; r < 3; ++r) {
        const glm::mat3 rot(
            glm::mat3_cast(glm::normalize(glm::dquat(g(rng), g(rng), g(rng), g(rng)))));
        for (double theta : {0.0, 45.0, 80.0}) {
          const glm::vec3 wo = lobe_view(glm::vec3(direction(theta, 30.0 * r)));
          const glm::vec3 got =
              metal_unoccluded(view, packed, colored, white, rot, wo, glm::vec3(0, 0, 1));
          const glm::dvec3 want =
              brute_force(e.chain, colored, rot, wo) + brute_force(e.chain, white, rot, wo);
          // In units of what the lobe receives from a constant light of the map's mean radiance.
          const glm::dvec3 scale = mean * (albedo(colored, wo) + albedo(white, wo));
          for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(got[c] - want[c]) / scale[c]);
        }
      }
      std::printf("[glossy] %s, roughness %.1f: worst error %.4f (bound %.3f)\n", e.name.c_str(),
                  roughness, worst, bound);
      EXPECT_LT(worst, bound) << e.name << " at roughness " << roughness;
    }
  }
}

// Under a normal map nothing arrives from below V's plane (the surface is there), which the
// sample's turned frame sees tilted: the horizon 9 degrees off the local normal, grazing views
// leaning towards and away from the tilt, where the cut-off part is largest. U must match the
// brute force clipped there as closely as the unclipped U matches the unclipped brute force
// (forest.exr, roughness 0.3).
// Measured: worst error 0.0155 against the clipped brute force, where the unclipped U's against
// the unclipped brute force is 0.0169 (the quadrature's own error at 85 degrees); the cut-off
// part is up to 0.049 of what the lobe receives from a constant light, so the test fails without
// the clip.
TEST(GlossyLobe, UnoccludedLightStopsAtTheVisibilityHorizon) {
  const Case forest = environments()[1];
  const lighting::SplitEnvironment split = lighting::split_environment(forest.chain);
  const std::vector<glm::vec4> packed = split.packed();
  const LightView view{&split.remainder, packed, nullptr, nullptr};
  const glm::dvec3 mean = lighting::base_integral(forest.chain) / kFourPi;
  const LobeShape colored = packed_shape("mr-uniform-colored", 0.3, 1.0);
  const LobeShape white = packed_shape("mr-uniform-white", 0.3, 1.0);
  const float tilt = float(9.0 * kPi / 180.0);
  const glm::vec3 horizon(std::sin(tilt), 0.0f, std::cos(tilt));
  double worst = 0, cut = 0, worst_whole = 0;
  for (int r = 0; r < 2; ++r) {
    const glm::mat3 rot = glm::mat3_cast(
        glm::angleAxis(0.7f + 1.9f * float(r), glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f))));
    for (double theta : {60.0, 80.0, 85.0}) {
      for (double phi : {0.0, 180.0}) {
        const glm::vec3 wo = lobe_view(glm::vec3(direction(theta, phi)));
        const glm::vec3 got = metal_unoccluded(view, packed, colored, white, rot, wo, horizon);
        const glm::dvec3 want = brute_force(forest.chain, colored, rot, wo, horizon) +
                                brute_force(forest.chain, white, rot, wo, horizon);
        const glm::dvec3 whole =
            brute_force(forest.chain, colored, rot, wo) + brute_force(forest.chain, white, rot, wo);
        const glm::vec3 unclipped =
            metal_unoccluded(view, packed, colored, white, rot, wo, glm::vec3(0, 0, 1));
        const glm::dvec3 scale = mean * (albedo(colored, wo) + albedo(white, wo));
        for (int c = 0; c < 3; ++c) {
          worst = std::max(worst, std::fabs(got[c] - want[c]) / scale[c]);
          cut = std::max(cut, (whole[c] - want[c]) / scale[c]);
          worst_whole = std::max(worst_whole, std::fabs(unclipped[c] - whole[c]) / scale[c]);
        }
      }
    }
  }
  std::printf(
      "[glossy] horizon tilted 9 degrees: worst error %.4f (unclipped against unclipped %.4f), "
      "largest cut-off part %.4f\n",
      worst, worst_whole, cut);
  EXPECT_GT(cut, 0.03);  // so that a missing clip shows
  EXPECT_LT(worst, 0.018);
  EXPECT_LT(worst, worst_whole + 0.002);  // the clip adds nothing to the quadrature's own error
}

// A floor: the local frame's normal is the map's up, about which the environment turns, so the
// lobe's clipping plane is the map's horizon. sunset.exr's brightest band lies just above it,
// over a dark ground. U's samples near the plane read mips whose filter reaches across it; from
// the plain remainder they read the ground, which the lobe never sees, and U came out low (0.5 to
// 0.7 % on the bumped-floor golden). The mirrored chain (light_split.h remainder_above) gives them
// the light just above the plane instead. U's remainder part is compared with the brute force of
// R over the upper hemisphere, at views up to 70 degrees (the goldens score the floor seen at
// least 20 degrees above it) and four turns of the environment, in the units of the test above.
// Measured, mean relative error (bias) and worst error, mirrored against plain:
//   sky + sun   r0.1 +0.10 % / 0.0021, r0.3 -0.05 % / 0.0053, r0.6 +0.01 % / 0.0025 (the same:
//               the sky is smooth across the horizon);
//   forest.exr  r0.1 +1.05 % / 0.212 (plain +0.94 % / 0.214), r0.3 -0.40 % / 0.037 (plain -0.80 %
//               / 0.040), r0.6 -0.65 % / 0.036 (plain -0.82 % / 0.039);
//   sunset.exr  r0.1 +0.26 % / 0.0105 (plain +0.22 % / 0.0136), r0.3 -0.03 % / 0.0124 (plain
//               -0.55 % / 0.0193), r0.6 -0.46 % / 0.0176 (plain -1.05 % / 0.0262).
// Roughness 0.1 under forest.exr is off by up to 2.5 % of what it receives where its 1-degree lobe
// reads the capped plateau round the sun, mirror or not: the lattice's aliasing, open (issue 16),
// so only its bias is bounded.
TEST(GlossyLobe, UnoccludedLightOfAFloorMatchesBruteForce) {
  const std::vector<Case> envs = environments();
  const std::vector<double> roughnesses = {0.1, 0.3, 0.6};
  // By environment (sky, forest, sunset) and roughness: |bias| and worst error (0: not bounded).
  const double bias_bound[3][3] = {
      {0.002, 0.002, 0.002}, {0.012, 0.005, 0.0075}, {0.003, 0.001, 0.0055}};
  const double worst_bound[3][3] = {
      {0.003, 0.006, 0.003}, {0.0, 0.040, 0.038}, {0.012, 0.014, 0.019}};
  for (size_t k = 0; k < envs.size(); ++k) {
    const Case& e = envs[k];
    const lighting::SplitEnvironment split = lighting::split_environment(e.chain);
    const std::vector<glm::vec4> packed = split.packed();
    const LightView mirrored{&split.remainder, packed, nullptr, nullptr, &split.remainder_above};
    const LightView plain{&split.remainder, packed, nullptr, nullptr, nullptr};
    const glm::dvec3 mean = lighting::base_integral(e.chain) / kFourPi;
    for (size_t q = 0; q < roughnesses.size(); ++q) {
      const double roughness = roughnesses[q];
      const LobeShape colored = packed_shape("mr-uniform-colored", roughness, 1.0);
      const LobeShape white = packed_shape("mr-uniform-white", roughness, 1.0);
      double worst = 0, worst_plain = 0, bias = 0, bias_plain = 0;
      int count = 0;
      for (int r = 0; r < 4; ++r) {
        const float a = 0.4f + 1.57f * float(r);
        const glm::vec3 n(0.0f, 1.0f, 0.0f), t(std::cos(a), 0.0f, -std::sin(a));
        const glm::mat3 rot(t, glm::cross(n, t), n);
        for (double theta : {0.0, 30.0, 50.0, 70.0}) {
          for (double phi : {0.0, 120.0, 240.0}) {
            const glm::vec3 wo = lobe_view(glm::vec3(direction(theta, phi)));
            const glm::vec3 horizon(0, 0, 1);
            const glm::dvec3 want = brute_force(split.remainder, colored, rot, wo) +
                                    brute_force(split.remainder, white, rot, wo);
            const glm::vec3 got = remainder_part(mirrored, colored, white, rot, wo, horizon);
            const glm::vec3 got_plain = remainder_part(plain, colored, white, rot, wo, horizon);
            const glm::dvec3 scale = mean * (albedo(colored, wo) + albedo(white, wo));
            for (int c = 0; c < 3; ++c) {
              worst = std::max(worst, std::fabs(got[c] - want[c]) / scale[c]);
              worst_plain = std::max(worst_plain, std::fabs(got_plain[c] - want[c]) / scale[c]);
              bias += (got[c] - want[c]) / want[c];
              bias_plain += (got_plain[c] - want[c]) / want[c];
              ++count;
            }
          }
        }
      }
      bias /= count;
      bias_plain /= count;
      std::printf(
          "[glossy] floor, %s, roughness %.1f: bias %+.4f, worst %.4f (plain remainder: %+.4f, "
          "%.4f)\n",
          e.name.c_str(), roughness, bias, worst, bias_plain, worst_plain);
      EXPECT_LT(std::fabs(bias), bias_bound[k][q]) << e.name << " at roughness " << roughness;
      if (worst_bound[k][q] > 0.0) {
        EXPECT_LT(worst, worst_bound[k][q]) << e.name << " at roughness " << roughness;
      }
    }
  }
}

}  // namespace
// The footprint-widened GGX (specular antialiasing): normalised for any covariance, the
// isotropic GGX without one, and wider along the footprint's axis. Slope space makes the integral
// plain: dh = h.z^3 ds, so integral D h.z dh = integral D h.z^4 ds over the slope plane, here a
// midpoint sum over |s| < 200 sqrt(largest eigenvalue), whose tail beyond is under 3e-5.
TEST(GlossyLobe, FootprintWidenedDistributionIsNormalised) {
  struct Case {
    float a2;
    glm::vec3 c;
  };
  for (const Case& k :
       {Case{0.01f, glm::vec3(0.0f)}, Case{0.01f, glm::vec3(0.004f, 0.001f, 0.0005f)},
        Case{1e-4f, glm::vec3(0.02f, -0.005f, 0.003f)},
        Case{0.0081f, glm::vec3(0.0f, 0.0f, 0.05f)}}) {
    const double big = double(k.a2) + std::max(k.c.x, k.c.z) + std::abs(k.c.y);
    const double r = 200.0 * std::sqrt(big);
    const int n = 4000;
    const double ds = 2.0 * r / n;
    double sum = 0.0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double sx = -r + (i + 0.5) * ds, sy = -r + (j + 0.5) * ds;
        const glm::dvec3 hd = glm::normalize(glm::dvec3(sx, sy, 1.0));
        const double hz2 = hd.z * hd.z;
        sum += double(ggx_distribution(k.a2, k.c, glm::vec3(hd))) * hz2 * hz2 * ds * ds;
      }
    }
    EXPECT_NEAR(sum, 1.0, 2e-3) << "a2 " << k.a2 << " c " << k.c.x << " " << k.c.y << " " << k.c.z;
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int t = 0; t < 100; ++t) {
    const glm::vec3 h = glm::normalize(glm::vec3(u(rng), u(rng), 1.5f + u(rng)));
    const float a2 = 0.001f + 0.2f * (u(rng) + 1.0f);
    const float k = (h.x * h.x + h.y * h.y) + a2 * h.z * h.z;
    const float iso = a2 / (3.14159265f * k * k);
    EXPECT_NEAR(ggx_distribution(a2, glm::vec3(0.0f), h), iso, 1e-5f * iso);
  }
  // A footprint along x: at equal slope, the lobe reaches further along x than along y.
  const glm::vec3 c(0.01f, 0.0f, 0.0f);
  const glm::vec3 along = glm::normalize(glm::vec3(0.1f, 0.0f, 1.0f));
  const glm::vec3 across = glm::normalize(glm::vec3(0.0f, 0.1f, 1.0f));
  EXPECT_GT(ggx_distribution(0.001f, c, along), 4.0f * ggx_distribution(0.001f, c, across));
}

}  // namespace trillium::cpu

namespace trillium::cpu {
namespace {

// Two triangles in the plane z = 0 meeting along x = 0, seen from (0, 0, 5): A (x < 0) with
// every normal +Z, so that its own extrapolation sees no spread, and B (x > 0) whose corner at
// (1, -1) turns its normal towards +X.
struct Crease {
  std::vector<gpu::RenderVertex> vertices;
  std::vector<glm::uvec4> triangles;
  gpu::RenderFrame frame{};
  KernelData k;
  glm::vec3 tilted = glm::normalize(glm::vec3(0.5f, 0.0f, 1.0f));

  explicit Crease(uint32_t b_primitive) {
    const auto vertex = [](glm::vec3 p, glm::vec3 n) {
      gpu::RenderVertex v{};
      v.position = glm::vec4(p, 1.0f);
      v.normal = glm::vec4(n, 0.0f);
      return v;
    };
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    vertices = {vertex({-1, -1, 0}, up), vertex({0, -1, 0}, up),     vertex({0, 1, 0}, up),
                vertex({0, -1, 0}, up),  vertex({1, -1, 0}, tilted), vertex({0, 1, 0}, up)};
    triangles = {glm::uvec4(0, 1, 2, 0), glm::uvec4(3, 4, 5, b_primitive)};
    frame.camera_position = glm::vec4(0.0f, 0.0f, 5.0f, 1.0f);
    k.frame = &frame;
    k.vertices = vertices;
    k.triangles = triangles;
  }
  static glm::vec3 ray_to(float x, float y) { return glm::normalize(glm::vec3(x, y, -5.0f)); }
  // The footprint of a sample on triangle `t` at (x, y), the next samples 0.03 across and down.
  glm::vec3 footprint(uint32_t t, float x, float y, glm::uvec2 next_ids) const {
    return footprint_covariance(k, t, glm::mat3(1.0f), ray_to(x, y), ray_to(x + 0.03f, y),
                                ray_to(x, y - 0.03f), next_ids);
  }
};

// Where the next sample across lies on the other side of a crease, the footprint holds the
// spread its own triangle's normal there shows; a triangle of another primitive, the sample's
// own triangle, or none adds nothing, and the larger estimate is kept.
TEST(GlossyLobe, FootprintSeesACreaseThroughTheNextSample) {
  const Crease same(0);
  const float x = -0.01f, y = 0.0f;
  const glm::vec3 alone = same.footprint(0, x, y, glm::uvec2(0u));
  EXPECT_EQ(alone, glm::vec3(0.0f)) << "A's normals are all +Z";
  // B at the next ray's hit (u = x along the -1 edge): (1 - u) +Z + u tilted, normalised.
  const float u = x + 0.03f;
  const glm::vec3 m = glm::normalize((1.0f - u) * glm::vec3(0.0f, 0.0f, 1.0f) + u * same.tilted);
  const glm::vec3 seen = same.footprint(0, x, y, glm::uvec2(2u, 0u));
  const float expected = m.x * m.x / 12.0f;
  EXPECT_GT(expected, 1e-6f);
  EXPECT_NEAR(seen.x, expected, 1e-3f * expected);
  EXPECT_NEAR(seen.y, 0.0f, 1e-9f);
  EXPECT_NEAR(seen.z, 0.0f, 1e-9f);
  EXPECT_EQ(same.footprint(0, x, y, glm::uvec2(1u, 1u)), alone) << "its own triangle";
  const Crease other(1);
  EXPECT_EQ(other.footprint(0, x, y, glm::uvec2(2u, 0u)), alone) << "another primitive";
  // On B, whose own extrapolation sees spread, A's flat normal is a second estimate: the
  // footprint is the larger of the two.
  const glm::vec3 own = same.footprint(1, 0.5f, y, glm::uvec2(0u));
  const glm::vec3 both = same.footprint(1, 0.5f, y, glm::uvec2(1u, 0u));
  EXPECT_GT(own.x, 0.0f);
  EXPECT_GE(both.x + both.z, own.x + own.z);
}

}  // namespace
}  // namespace trillium::cpu
