// BRDF slices: energy against the directional albedo, and accuracy against dense quadrature.
//
// Tolerances: energy within 1% of the directional albedo (1M importance samples) for every lobe
// at roughness 0.02, 0.3 and 1.0 and views from normal to 80 degrees (issue #4); Lambert's energy
// within 1e-3 of exactly 1; smooth slices within 1e-3 relative L2 of a 24 x 24 per-leaf quadrature.
#include "pipeline/slices/slice_projection.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "format/basis/geodesic_tree.h"
#include "format/basis/projection.h"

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

}  // namespace
}  // namespace trillium::pipeline
