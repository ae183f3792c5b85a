// The view grid's mirror orbits, and slices taken from their orbit's first slice against slices
// projected at their own views.
#include "pipeline/slices/slice_mirrors.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "format/basis/geodesic_tree.h"
#include "format/conventions/view_grid.h"
#include "pipeline/slices/slice_projection.h"

namespace trillium::pipeline {
namespace {

glm::dvec3 view_of(uint32_t slice, uint32_t n) {
  return conventions::slice_view(slice % n, slice / n, n);
}

TEST(SliceMirrors, OrbitsHoldEverySliceOnceAndMapViewsOntoTheFirst) {
  for (uint32_t n : {1u, 2u, 3u, 8u, 9u, 32u, 56u, 64u}) {
    std::vector<int> seen(size_t(n) * n, 0);
    size_t orbits = 0;
    for (const std::vector<MirroredSlice>& orbit : slice_orbits(n)) {
      ++orbits;
      ASSERT_FALSE(orbit.empty());
      ASSERT_LE(orbit.size(), 4u);
      EXPECT_FALSE(orbit.front().mirror_x || orbit.front().mirror_y);
      const glm::dvec3 first = view_of(orbit.front().slice, n);
      for (const MirroredSlice& s : orbit) {
        ASSERT_LT(s.slice, n * n);
        ++seen[s.slice];
        glm::dvec3 w = view_of(s.slice, n);
        if (s.mirror_x) w.x = -w.x;
        if (s.mirror_y) w.y = -w.y;
        EXPECT_NEAR(glm::distance(w, first), 0.0, 1e-12) << n << " slice " << s.slice;
      }
    }
    for (int c : seen) ASSERT_EQ(c, 1) << n;
    // About a quarter of the grid is projected (Burnside: (n^2 + 2n + (n odd)) / 4 orbits).
    EXPECT_EQ(orbits, size_t((n + 1) / 2) * ((n + 2) / 2)) << n;
  }
}

// A reflected slice against the slice projected at its own view, both by the bake's quadrature.
// The quadrature is itself symmetric for a lobe with one sampler (every leaf's points and the
// lobe's importance samples are the first view's reflected, to rounding): measured worst 3e-14 of
// the slice's peak. A mixture (the coloured lobe at 0 < metallic < 1) picks its sampler by the
// stratum's index, which the reflection does not keep, so there the two are two estimates of
// the same integral: measured worst 5.2e-6 of the peak, relative L2 1.8e-6, against the 1e-3
// relative L2 that the projection itself is held to (slice_projection_test.cpp).
TEST(SliceMirrors, ReflectedSlicesMatchSlicesProjectedAtTheirViews) {
  const int level = 4;
  const uint32_t n = 8;
  const auto& tree = basis::GeodesicTree::at_level(level);
  const LeafMirrors mirrors(level);
  const SliceQuadrature q{8, 100};
  // Every kind of lobe the bake slices (the mirrors hold only for lobes isotropic about the
  // normal: a new kind must join this list).
  std::vector<LobeModel> lobes = {LobeModel::mr_uniform(false, 1.0, 0.3),
                                  LobeModel::mr_uniform(true, 0.5, 0.6),
                                  LobeModel::phong_specular(200)};
  for (brdf::MrLobe term : brdf::kMrLobes) lobes.push_back(LobeModel::mr_term(term, 0.15));
  for (const LobeModel& lobe : lobes) {
    // A generic orbit of four: the one of (i, j) = (1, 2).
    std::vector<MirroredSlice> orbit;
    for (const std::vector<MirroredSlice>& o : slice_orbits(n))
      for (const MirroredSlice& s : o)
        if (s.slice == 2 * n + 1) orbit = o;
    ASSERT_EQ(orbit.size(), 4u);
    const std::vector<double> first =
        project_slice(lobe, view_of(orbit.front().slice, n), level, q);
    for (const MirroredSlice& s : orbit) {
      const std::vector<double> own = project_slice(lobe, view_of(s.slice, n), level, q);
      const std::vector<double> reflected = mirrors.reflect(first, s);
      double e2 = 0, r2 = 0, worst = 0, peak = 0;
      for (uint32_t t = 0; t < tree.leaf_count(); ++t) {
        const double a = tree.leaf_areas()[t], d = reflected[t] - own[t];
        e2 += a * d * d;
        r2 += a * own[t] * own[t];
        worst = std::max(worst, std::abs(d));
        peak = std::max(peak, own[t]);
      }
      std::printf("[slice-mirrors] %s r %.1f slice %u: relative L2 %.2e, worst %.2e of the peak\n",
                  lobe.kind().c_str(), lobe.roughness(), s.slice, std::sqrt(e2 / r2), worst / peak);
      EXPECT_LT(std::sqrt(e2 / r2), 1e-5) << lobe.kind() << " slice " << s.slice;
      EXPECT_LT(worst / peak, 2e-5) << lobe.kind() << " slice " << s.slice;
      if (!s.mirror_x && !s.mirror_y) {
        EXPECT_EQ(reflected, own);
      }
    }
  }
}

}  // namespace
}  // namespace trillium::pipeline
