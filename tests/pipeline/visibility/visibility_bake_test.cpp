// The visibility bake against analytic visible fractions. The tracing tests bake with
// VisibilityFill::kZero (V = 0 below the horizon), so the visible solid angle is the upper
// hemisphere's; the fill tests check the default's V = 1 below the shading horizon.
#include "pipeline/visibility/visibility_bake.h"

#include <cmath>
#include <numbers>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "format/basis/geodesic_tree.h"
#include "format/conventions/local_frame.h"

namespace trillium::pipeline {
namespace {

constexpr double kPi = std::numbers::pi;

// A rectangle through `centre` spanned by half-extents along u and v, facing n = u x v.
TriangleMesh quad(glm::vec3 centre, glm::vec3 u, glm::vec3 v) {
  TriangleMesh m;
  m.positions = {centre - u - v, centre + u - v, centre + u + v, centre - u + v};
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  m.normals.assign(4, n);
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

// A closed box between lo and hi (12 triangles, outward).
TriangleMesh box(glm::vec3 lo, glm::vec3 hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    m.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  }
  m.normals.assign(8, glm::vec3(0, 1, 0));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// Visible solid angle: sum over leaves of area times visible fraction.
double visible_solid_angle(const LeafQuadrature& q, std::span<const float> means) {
  const auto& tree = basis::GeodesicTree::at_level(q.level);
  double r = 0;
  for (uint32_t t = 0; t < tree.leaf_count(); ++t) r += tree.leaf_areas()[t] * means[t];
  return r;
}

SurfaceSample sample_at(glm::vec3 p, glm::vec3 n, glm::vec3 t) {
  return {p, n, n, t};
}

TEST(VisibilityBake, UnoccludedPointSeesItsHemisphere) {
  // The only geometry is far away below: nothing blocks the upper hemisphere.
  std::vector<TriangleMesh> meshes = {quad({0, -100, 0}, {1, 0, 0}, {0, 0, -1})};
  EmbreeScene scene(meshes);
  for (int level : {2, 4}) {
    const LeafQuadrature q = make_leaf_quadrature(level, 4);
    std::vector<float> v(q.leaf_count());
    VisibilityCounters c;
    bake_visibility(scene, q, sample_at({0, 0, 0}, {0, 1, 0}, {1, 0, 0}), v, &c,
                    VisibilityFill::kZero);
    // Leaves straddling the horizon are resolved by the 4 x 4 quadrature only.
    EXPECT_NEAR(visible_solid_angle(q, v), 2 * kPi, 1e-6) << level;  // exact horizon clipping
    EXPECT_GT(c.leaves_culled, q.leaf_count() / 3);
    for (float x : v) ASSERT_TRUE(x >= 0.0f && x <= 1.0f + 1e-6f);
  }
}

TEST(VisibilityBake, InfiniteWallHidesHalfTheHemisphere) {
  // A point on the floor 1 m from a (very large) vertical wall x = 1: every direction with
  // x > 0 hits the wall, so exactly half of the upper hemisphere stays visible: pi sr. A finite
  // wall of half-size H leaves a sliver of order d / H = 1e-4 sr.
  std::vector<TriangleMesh> meshes = {quad({1, 0, 0}, {0, 1e4f, 0}, {0, 0, 1e4f}),
                                      quad({0, 0, 0}, {1e4f, 0, 0}, {0, 0, -1e4f})};
  EmbreeScene scene(meshes);
  // The wall's edge on the sky is resolved by the rays: the error shrinks with the strata.
  for (auto [level, m, tol] : {std::tuple{4, 4, 0.015}, std::tuple{5, 8, 0.003}}) {
    const LeafQuadrature q = make_leaf_quadrature(level, m);
    std::vector<float> v(q.leaf_count());
    bake_visibility(scene, q, sample_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}), v, nullptr,
                    VisibilityFill::kZero);
    EXPECT_NEAR(visible_solid_angle(q, v), kPi, tol) << "level " << level << ", m " << m;
  }
}

TEST(VisibilityBake, FillMakesAnUnoccludedPointOneEverywhere) {
  // With V = 1 below the shading horizon an unoccluded point's V has no detail at all: every
  // leaf is exactly 1, straddling ones included (their parts add up to the whole leaf).
  std::vector<TriangleMesh> meshes = {quad({0, -100, 0}, {1, 0, 0}, {0, 0, -1})};
  EmbreeScene scene(meshes);
  for (int level : {2, 4}) {
    const LeafQuadrature q = make_leaf_quadrature(level, 2);
    std::vector<float> v(q.leaf_count());
    VisibilityCounters c;
    bake_visibility(scene, q, sample_at({0, 0, 0}, {0, 1, 0}, {1, 0, 0}), v, &c);
    for (uint32_t t = 0; t < q.leaf_count(); ++t) ASSERT_NEAR(v[t], 1.0f, 1e-6f) << "leaf " << t;
    EXPECT_GT(c.leaves_culled, q.leaf_count() / 3);  // the filled half costs no rays
  }
}

TEST(VisibilityBake, FillKeepsTheWedgeBetweenShadingAndGeometricPlanes) {
  // A shading normal tilted by theta from the geometric one: the directions above the shading
  // plane but below the geometric plane (a lune of 2 theta sr) come from inside the surface and
  // stay 0; below the shading plane V = 1. Unoccluded: the integral of V is 4 pi - 2 theta.
  std::vector<TriangleMesh> meshes = {quad({0, -100, 0}, {1, 0, 0}, {0, 0, -1})};
  EmbreeScene scene(meshes);
  for (double theta : {0.05, 0.3}) {
    const glm::vec3 ns(float(std::sin(theta)), float(std::cos(theta)), 0.0f);
    const SurfaceSample s{{0, 0, 0}, {0, 1, 0}, ns, {0, 0, 1}};
    const LeafQuadrature q = make_leaf_quadrature(4, 2);
    std::vector<float> v(q.leaf_count());
    bake_visibility(scene, q, s, v, nullptr);
    EXPECT_NEAR(visible_solid_angle(q, v), 4 * kPi - 2 * theta, 1e-5) << theta;
    std::vector<float> zero(q.leaf_count());
    bake_visibility(scene, q, s, zero, nullptr, VisibilityFill::kZero);
    EXPECT_NEAR(visible_solid_angle(q, zero), 2 * kPi, 1e-5) << theta;
  }
}

TEST(VisibilityBake, NoAcneOnAPlaneAtAnyScale) {
  for (float scale : {1e-3f, 1.0f, 1e4f}) {
    std::vector<TriangleMesh> meshes = {quad({0, 0, 0}, {10 * scale, 0, 0}, {0, 0, -10 * scale})};
    EmbreeScene scene(meshes);
    const LeafQuadrature q = make_leaf_quadrature(3, 2);
    std::vector<float> v(q.leaf_count());
    for (glm::vec3 p : {glm::vec3(0.123f, 0, -0.77f), glm::vec3(3.3f, 0, 7.1f)}) {
      bake_visibility(scene, q, sample_at(p * scale, {0, 1, 0}, {1, 0, 0}), v, nullptr,
                      VisibilityFill::kZero);
      // Everything above the plane is visible: compare with the unoccluded answer.
      std::vector<TriangleMesh> none = {quad({0, -1e6f, 0}, {1, 0, 0}, {0, 0, -1})};
      EmbreeScene empty(none);
      std::vector<float> ref(q.leaf_count());
      bake_visibility(empty, q, sample_at(p * scale, {0, 1, 0}, {1, 0, 0}), ref, nullptr,
                      VisibilityFill::kZero);
      for (uint32_t t = 0; t < q.leaf_count(); ++t) ASSERT_EQ(v[t], ref[t]) << "scale " << scale;
    }
  }
}

TEST(VisibilityBake, NoLeakThroughAThinWall) {
  // A 0.1 mm thick wall whose foot is 0.05 mm from the sample: it still blocks everything
  // towards it.
  for (float scale : {1.0f, 100.0f}) {
    std::vector<TriangleMesh> meshes = {
        box({5e-5f * scale, 0, -10 * scale}, {1.5e-4f * scale, 10 * scale, 10 * scale}),
        quad({0, 0, 0}, {20 * scale, 0, 0}, {0, 0, -20 * scale})};
    EmbreeScene scene(meshes);
    const LeafQuadrature q = make_leaf_quadrature(3, 3);
    std::vector<float> v(q.leaf_count());
    bake_visibility(scene, q, sample_at({0, 0, 0}, {0, 1, 0}, {0, 0, 1}), v, nullptr,
                    VisibilityFill::kZero);
    // Local frame: t = +Z world, b = n x t = -X world... directions towards the wall have world
    // x > 0. Check every ray direction with world x > 0.05 (away from grazing) is blocked.
    const auto frame = conventions::make_local_frame(glm::vec3(0, 1, 0), glm::vec3(0, 0, 1));
    for (uint32_t t = 0; t < q.leaf_count(); ++t) {
      bool all_towards_wall = true;
      for (int k = 0; k < 3; ++k) {
        const glm::vec3 w = frame.to_world(q.corners[3 * t + k]);
        all_towards_wall = all_towards_wall && w.x > 0.05f && w.y > 0.0f;
      }
      if (all_towards_wall) {
        ASSERT_EQ(v[t], 0.0f) << "leaf " << t << " scale " << scale;
      }
    }
    EXPECT_NEAR(visible_solid_angle(q, v), kPi, 0.05);
  }
}

TEST(VisibilityBake, BoxOccluderConvergesWithRaysPerLeaf) {
  std::vector<TriangleMesh> meshes = {box({0.3f, 0.0f, -0.4f}, {0.9f, 0.8f, 0.5f})};
  EmbreeScene scene(meshes);
  const SurfaceSample s = sample_at({0, 0, 0}, {0, 1, 0}, {1, 0, 0});
  std::vector<double> estimates;
  for (int m : {1, 2, 4, 8, 16}) {
    const LeafQuadrature q = make_leaf_quadrature(3, m);
    std::vector<float> v(q.leaf_count());
    bake_visibility(scene, q, s, v, nullptr, VisibilityFill::kZero);
    estimates.push_back(visible_solid_angle(q, v));
  }
  // Errors against the finest estimate shrink as the strata shrink.
  const double ref = estimates.back();
  EXPECT_LT(std::fabs(estimates[3] - ref), std::fabs(estimates[0] - ref) + 1e-9);
  EXPECT_LT(std::fabs(estimates[3] - ref), 0.01);
  // The box at (0.3..0.9, 0..0.8, -0.4..0.5) seen from the origin: analytic solid angle of its
  // visible faces is not simple, but it must block something and not everything.
  EXPECT_GT(ref, 0.5 * 2 * kPi);
  EXPECT_LT(ref, 0.95 * 2 * kPi);
}

TEST(VisibilityBake, DeterministicAndGeneratedRaysMatchTraced) {
  std::vector<TriangleMesh> meshes = {box({-0.5f, 0.2f, -0.5f}, {0.5f, 0.4f, 0.5f})};
  EmbreeScene scene(meshes);
  const LeafQuadrature q = make_leaf_quadrature(4, 2);
  const SurfaceSample s =
      sample_at({0.1f, 0, 0.2f}, glm::normalize(glm::vec3(0.1f, 1, 0)), {1, 0, 0});
  std::vector<float> a(q.leaf_count()), b(q.leaf_count());
  VisibilityCounters c;
  bake_visibility(scene, q, s, a, &c);
  bake_visibility(scene, q, s, b, nullptr);
  EXPECT_EQ(a, b);
  std::vector<RTCRay> rays;
  generate_visibility_rays(q, s, rays);
  EXPECT_EQ(rays.size(), c.rays);
}

}  // namespace
}  // namespace trillium::pipeline
