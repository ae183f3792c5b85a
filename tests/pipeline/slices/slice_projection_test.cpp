// BRDF slices: energy against the directional albedo, and accuracy against dense quadrature.
//
// Tolerances: energy within 1% of the directional albedo (1M importance samples) for every lobe
// at roughness 0.02, 0.3 and 1.0 and views from normal to 80 degrees (issue #4); Lambert's energy
// within 1e-3 of exactly 1; smooth slices within 1e-3 relative L2 of a 24 x 24 per-leaf quadrature.
// Albedo samples (format 1.2) within 1e-3 of 4x finer strata; a corrected view-grid blend within
// 1 % of the albedo at the view for grids of 2 to 8 views per side.
#include "pipeline/slices/slice_projection.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "format/basis/geodesic_tree.h"
#include "format/basis/projection.h"
#include "format/conventions/view_grid.h"

namespace trillium::pipeline {
namespace {

double energy(const std::vector<double>& means, int level) {
  const auto& t = basis::GeodesicTree::at_level(level);
  double e = 0;
  for (uint32_t i = 0; i < t.leaf_count(); ++i) e += t.leaf_areas()[i] * means[i];
  return e;
}

glm::dvec3 view(double theta_deg, double phi_deg = 20) {
  const double t = theta_deg * std::numbers::pi / 180, p = phi_deg * std::numbers::pi / 180;
  return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)};
}

TEST(SliceProjection, LambertEnergyIsOne) {
  for (int level : {1, 3, 5}) {
    const auto m = project_slice(LobeModel::lambert(), {0, 0, 1}, level, {8, 256});
    EXPECT_NEAR(energy(m, level), 1.0, 1e-3) << level;
  }
}

TEST(SliceProjection, EnergyMatchesAlbedoForSharpAndRoughLobes) {
  std::vector<LobeModel> lobes;
  for (double r : {0.02, 0.3, 1.0}) {
    lobes.push_back(LobeModel::mr_uniform(true, 0.0, r));
    lobes.push_back(LobeModel::mr_uniform(false, 0.0, r));
    lobes.push_back(LobeModel::mr_uniform(false, 1.0, r));
  }
  lobes.push_back(LobeModel::phong_specular(2000));
  for (const LobeModel& lobe : lobes) {
    for (double theta : {0.0, 45.0, 80.0}) {
      const glm::dvec3 wo = view(theta);
      const double albedo = directional_albedo(lobe, wo, 1024);
      const auto m = project_slice(lobe, wo, 5);
      // (Schlick-weighted terms all but vanish at normal incidence: hence an absolute floor of
      // 1e-4, 1% of 1% of a white albedo.)
      EXPECT_NEAR(energy(m, 5), albedo, 0.01 * albedo + 1e-4)
          << lobe.kind() << " r " << lobe.roughness() << " m " << lobe.metallic() << " theta "
          << theta << " albedo " << albedo;
      for (double v : m) ASSERT_TRUE(std::isfinite(v) && v >= 0);
    }
  }
}

TEST(SliceProjection, SmoothSlicesMatchDenseQuadrature) {
  for (const LobeModel& lobe : {LobeModel::lambert(), LobeModel::mr_uniform(false, 0.5, 1.0)}) {
    const glm::dvec3 wo = view(30);
    const auto m = project_slice(lobe, wo, 4);
    const auto& t = basis::GeodesicTree::at_level(4);
    const auto ref = basis::project_leaf_means(
        t, [&](const glm::dvec3& w) { return w.z > 0 ? lobe.eval(wo, w) * w.z : 0.0; }, 24);
    double e2 = 0, r2 = 0;
    for (uint32_t i = 0; i < t.leaf_count(); ++i) {
      e2 += t.leaf_areas()[i] * (m[i] - ref[i]) * (m[i] - ref[i]);
      r2 += t.leaf_areas()[i] * ref[i] * ref[i];
    }
    EXPECT_LT(std::sqrt(e2 / r2), 1e-3) << lobe.kind();
  }
}

TEST(SliceProjection, AlbedoSamplesMatchFinerQuadrature) {
  // The bake's samples (256^2 strata) against 1024^2 strata: within 1e-3 (measured worst 5e-4,
  // GGX at roughness 0.3; 3e-5 for sharp lobes).
  for (const LobeModel& lobe :
       {LobeModel::mr_uniform(true, 1.0, 1.0), LobeModel::mr_uniform(false, 0.0, 0.3),
        LobeModel::mr_uniform(true, 1.0, 0.3), LobeModel::phong_specular(200)}) {
    for (uint32_t k : {0u, 45u, 80u, 90u}) {
      EXPECT_NEAR(albedo_sample(lobe, k), albedo_sample(lobe, k, kAlbedoSamples, 1024), 1e-3)
          << lobe.kind() << " " << k;
    }
  }
}

// A view grid's blend, corrected, has the lobe's albedo at every view (a white furnace is exact
// at any grid size), where the bare blend of a rough metal's slices is far off at coarse grids.
TEST(SliceProjection, CorrectedBlendHasTheAlbedoAtAnyGridSize) {
  // A roughness-1 metal's two lobes: (1 - F_s) D Vis and the Schlick term F_s D Vis (~0 at the
  // normal, so its bare blend with horizon slices is off by orders of magnitude there).
  for (const LobeModel& metal :
       {LobeModel::mr_uniform(true, 1.0, 1.0), LobeModel::mr_uniform(false, 1.0, 1.0)}) {
    std::vector<float> albedo(kAlbedoSamples);
    for (uint32_t k = 0; k < kAlbedoSamples; ++k) albedo[k] = float(albedo_sample(metal, k));
    const auto& tree = basis::GeodesicTree::at_level(2);
    for (uint32_t n : {2u, 4u, 8u}) {
      std::vector<float> energy(n * n);
      for (uint32_t j = 0; j < n; ++j) {
        for (uint32_t i = 0; i < n; ++i) {
          const auto m = project_slice(metal, conventions::slice_view(i, j, n), 2, {4, 128});
          double e = 0;
          for (uint32_t t = 0; t < tree.leaf_count(); ++t) e += tree.leaf_areas()[t] * m[t];
          energy[j * n + i] = float(e);
        }
      }
      double worst = 0, worst_bare = 0;
      for (double theta : {10.5, 30.3, 44.7, 60.2, 75.5, 85.5, 89.5}) {
        const glm::dvec3 wo = view(theta, 33);
        const double exact = directional_albedo(metal, wo, 512);
        const conventions::SliceWeights s = conventions::slice_weights(wo, n);
        const double c =
            conventions::energy_correction(albedo.data(), kAlbedoSamples, energy.data(), s, wo);
        double bare = 0;
        for (int q = 0; q < 4; ++q) bare += s.weight[q] * energy[s.slice[q]];
        worst = std::max(worst, std::fabs(c * bare / exact - 1));
        worst_bare = std::max(worst_bare, std::fabs(bare / exact - 1));
      }
      // 1e-2 (measured 2e-3 at most): the albedo samples' linear interpolation and quadrature.
      EXPECT_LT(worst, 1e-2) << metal.kind() << " " << n;
      std::cout << metal.kind() << ", " << n << " x " << n << " views: corrected within "
                << worst * 100 << " %, bare blend " << worst_bare * 100 << " %\n";
    }
  }
}

}  // namespace
}  // namespace trillium::pipeline
