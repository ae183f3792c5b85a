// Scenes that state their own answer, rendered by the reference integrator:
//   - white furnace: constant environment 1, unoccluded Lambertian sphere of albedo 1 -> 1;
//   - a two-tone environment (L_up above the horizon, L_down below) on a Lambertian facet of
//     normal n: L_o = albedo (L_up (1 + n_y) + L_down (1 - n_y)) / 2 (MIS with light sampling);
//   - a point on a plane at distance d from a wall of height h in a constant environment:
//     visible cosine-weighted fraction (1 + cos beta) / 2 with tan beta = h / d (derivation at
//     the test);
//   - no acne on a plane lit by a grazing sun, near the origin and 10 km away from it;
//   - no light leaking through a 1 mm wall: the ground in its shadow stays exactly black.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/conventions/environment_mapping.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/reference/integrator.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/random.h"
#include "pipeline/reference/renderer.h"
#include "tests/pipeline/reference/test_scenes.h"

namespace trillium::reference {
namespace {

using conventions::kPi;
using testing::SceneBuilder;

struct Estimate {
  glm::dvec3 mean{0.0}, standard_error{0.0};
};

// n samples of the radiance seen along one ray (a fixed point: no pixel footprint).
Estimate estimate_ray(const DirectLighting& integrator, const glm::dvec3& origin,
                      const glm::dvec3& direction, int n, uint64_t seed) {
  // Independent samples, so the standard error below is an honest one.
  PixelSampler sampler(SamplerKind::kIndependent, seed, 1);
  glm::dvec3 s(0.0), s2(0.0);
  for (int i = 0; i < n; ++i) {
    const glm::dvec3 v = integrator.trace(origin, direction, sampler.sample(uint32_t(i))).radiance;
    s += v;
    s2 += v * v;
  }
  Estimate e;
  e.mean = s / double(n);
  e.standard_error = glm::sqrt(glm::max(s2 / double(n) - e.mean * e.mean, 0.0) / double(n));
  return e;
}

void look_at(pipeline::LoadedScene& s, const glm::dvec3& from, const glm::dvec3& to, double fov,
             int size) {
  s.desc.camera.position = from;
  s.desc.camera.target = to;
  s.desc.camera.up = {0, 1, 0};
  s.desc.camera.fov_y_deg = fov;
  s.desc.width = s.desc.height = size;
}

// An albedo-1 Lambertian unit sphere alone in a constant environment of 1, 48 x 48 pixels.
image::Image render_furnace(bool smooth, int spp) {
  SceneBuilder b;
  b.add_mesh(testing::make_sphere({0, 0, 0}, 1.0, 3, smooth), b.add_lambert(glm::dvec3(1.0)));
  look_at(b.scene, {0.0, 0.5, 4.0}, {0, 0, 0}, 40.0, 48);
  scene::Environment env;
  env.constant = glm::dvec3(1.0);
  const Lighting lighting(env, nullptr);
  RenderOptions o;
  o.spp = spp;
  return render(b.scene, lighting, o);
}

// White furnace, flat-shaded: with a constant environment the light has nothing to sample
// (MIS compensation leaves it to BRDF sampling) and cosine sampling of a Lambertian albedo 1
// weighs every sample exactly 1, so every pixel (covered or not: misses see the environment)
// is 1 to float rounding.
TEST(WhiteFurnace, FlatLambertianSphereIsExactlyOne) {
  const image::Image img = render_furnace(/*smooth=*/false, 16);
  double worst = 0.0, covered = 0.0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(img.at(x, y, c) - 1.0));
      covered += img.at(x, y, 3);
    }
  EXPECT_LE(worst, 1e-6);
  EXPECT_GT(covered, 0.3 * img.width * img.height);  // the sphere fills much of the frame
  EXPECT_EQ(img.at(24, 24, 3), 1.0f);
}

// With interpolated (exact sphere) normals, light from below a facet's geometric tangent plane
// is blocked although the shading normal would accept it: a loss bounded by the projected
// solid angle of the sliver between the two planes, sin^2 of the normals' angle (under 4
// degrees on this 1280-face sphere: < 0.5%), and never a gain. Each sample is then 1 or 0, so
// single pixels scatter binomially (64 samples: a few lost ones), the mean does not.
TEST(WhiteFurnace, SmoothLambertianSphereLosesOnlyTheGeometricHorizonSliver) {
  const image::Image img = render_furnace(/*smooth=*/true, 64);
  double sum = 0.0, lo = 1.0, hi = 0.0;
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y, 3) < 1.0f) continue;
      sum += img.at(x, y, 1);
      lo = std::min(lo, double(img.at(x, y, 1)));
      hi = std::max(hi, double(img.at(x, y, 1)));
      ++n;
    }
  std::printf("smooth furnace: mean %.5f, min %.5f, max %.5f over %d covered pixels\n", sum / n, lo,
              hi, n);
  EXPECT_LE(hi, 1.0 + 1e-6);
  EXPECT_GT(lo, 0.9);
  EXPECT_GT(sum / n, 0.995);
}

// Two-tone environment map (rows above the equator L_up, below L_down; the boundary is a texel
// boundary, so the nearest lookup splits exactly at the horizon). For a facet of normal n the
// upper hemisphere's projected solid angle is pi (1 + n_y) / 2, so
//   L_o = albedo (L_up (1 + n_y) + L_down (1 - n_y)) / 2.
// The upper half stands above the mean, so light sampling and BRDF sampling both take part.
TEST(Analytic, TwoToneEnvironmentOnFacets) {
  SceneBuilder b;
  const double albedo = 0.7;
  b.add_mesh(testing::make_sphere({0, 0, 0}, 1.0, 2, /*smooth=*/false),
             b.add_lambert(glm::dvec3(albedo)));
  auto map = std::make_shared<image::Image>(32, 16, 3);
  const double up = 2.0, down = 0.25;
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) map->at(x, y, c) = float(y < 8 ? up : down);
  scene::Environment env;
  env.rotation_deg = 25.0;
  const Lighting lighting(env, map);
  ASSERT_TRUE(lighting.has_power());
  const pipeline::EmbreeScene tracer(b.scene.meshes);
  const DirectLighting integrator(b.scene, tracer, lighting);
  const glm::dvec3 eye{0.3, 0.2, 5.0};
  int checked = 0;
  for (double sx : {-0.6, -0.2, 0.1, 0.5})
    for (double sy : {-0.7, -0.3, 0.2, 0.6}) {
      const glm::dvec3 dir = glm::normalize(glm::dvec3(sx, sy, 0.0) - eye);
      const auto hit = tracer.intersect(eye, dir);
      ASSERT_TRUE(hit.has_value());
      const SurfacePoint sp = make_surface_point(b.scene, *hit, dir);
      const double ny = sp.geometric_normal.y;
      const double expected = albedo * (up * (1.0 + ny) + down * (1.0 - ny)) / 2.0;
      const Estimate e = estimate_ray(integrator, eye, dir, 20000, 100 + checked);
      EXPECT_NEAR(e.mean.x, expected, 5.0 * e.standard_error.x + 1e-9) << "n_y = " << ny;
      EXPECT_LT(e.standard_error.x, 0.01 * expected);
      ++checked;
    }
}

// A point P on the ground (normal +Y) at distance d from a vertical wall (the plane x = 0,
// height h, very long in z), in a constant environment L. Directions with w_x >= 0 are free;
// a direction with w_x < 0 meets the wall's plane at height h' = d w_y / (-w_x), so it is
// blocked when its elevation in the (x, y) plane, atan(w_y / -w_x), is below beta = atan(h/d).
// That set is the lune between the ground and the plane tilted by beta about the z axis;
// parametrising it by w = (-sin a cos p, sin a sin p, cos a), a in [0, pi], p in [0, beta],
// its projected solid angle is int int sin^2(a) sin(p) da dp = (pi / 2)(1 - cos beta). So the
// cosine-weighted visible fraction (radiance / (albedo L)) is
//   F = 1 - (1 - cos beta) / 2 = (1 + cos beta) / 2
// (1/2 for an infinitely tall wall). The finite length (|z| <= 100 h) hides a band below the
// elevation atan(h / 100 h): at most sin^2 = 1e-4 of F; the ray offset (eps ~ 4e-4 on a
// ground of half-size 100) shifts F by < 1e-4.
TEST(Analytic, VisibleFractionBesideAWall) {
  SceneBuilder b;
  const uint32_t m = b.add_lambert(glm::dvec3(1.0));
  const double h = 1.0;
  b.add_mesh(testing::make_horizontal_quad(-100, 100, -100, 100, 0.0), m);
  pipeline::TriangleMesh wall;
  wall.positions = {{0, 0, -100}, {0, 0, 100}, {0, float(h), 100}, {0, float(h), -100}};
  wall.normals.assign(4, glm::vec3(1, 0, 0));
  wall.triangles = {{0, 1, 2}, {0, 2, 3}};
  b.add_mesh(wall, m);
  scene::Environment env;
  env.constant = glm::dvec3(1.0);
  const Lighting lighting(env, nullptr);
  const pipeline::EmbreeScene tracer(b.scene.meshes);
  const DirectLighting integrator(b.scene, tracer, lighting);
  for (double d : {0.25, 1.0, 4.0}) {
    const double beta = std::atan(h / d);
    const double expected = (1.0 + std::cos(beta)) / 2.0;
    const Estimate e =
        estimate_ray(integrator, {d, 3.0, 0.3}, {0.0, -1.0, 0.0}, 200000, uint64_t(d * 1000));
    std::printf("wall: d = %.2f h, F = %.5f +- %.5f, analytic (1 + cos beta) / 2 = %.5f\n", d,
                e.mean.x, e.standard_error.x, expected);
    EXPECT_NEAR(e.mean.x, expected, 5.0 * e.standard_error.x + 3e-4) << "d = " << d;
  }
}

// A sun of angular radius r and radiance L at elevation e over a Lambertian plane of albedo a
// gives exactly a L sin^2(r) sin(e) (the cone lies above the plane, and the integral of the
// cosine over a cone is pi sin^2(r) times the cosine of its axis). Self-intersection ("acne")
// would darken pixels; checked near the origin and 10 km away, where float rounding is 1e4
// times coarser.
TEST(Analytic, NoAcneOnAPlane) {
  for (double c : {0.0, 1e4}) {
    SceneBuilder b;
    const double albedo = 0.6;
    b.add_mesh(testing::make_horizontal_quad(c - 100, c + 100, c - 100, c + 100, 0.0),
               b.add_lambert(glm::dvec3(albedo)));
    look_at(b.scene, {c - 3.0, 2.0, c - 3.0}, {c, 0.0, c}, 30.0, 32);
    scene::Environment env;
    scene::Sun sun;
    const double elevation = 30.0 * kPi / 180.0;
    sun.direction = {std::cos(elevation) * 0.6, std::sin(elevation), std::cos(elevation) * 0.8};
    sun.angular_radius_deg = 0.5;
    sun.radiance = glm::dvec3(1e4);
    env.sun = sun;
    const Lighting lighting(env, nullptr);
    RenderOptions o;
    o.spp = 16;
    const image::Image img = render(b.scene, lighting, o);
    const double r = 0.5 * kPi / 180.0;
    const double expected = albedo * 1e4 * std::sin(r) * std::sin(r) * std::sin(elevation);
    double worst = 0.0, sum = 0.0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        ASSERT_EQ(img.at(x, y, 3), 1.0f);
        worst = std::max(worst, std::abs(img.at(x, y, 0) / expected - 1.0));
        sum += img.at(x, y, 0);
      }
    std::printf("plane at %g m: mean %.6f of the analytic value, worst pixel %.4f%% off\n", c,
                sum / (img.width * img.height) / expected, 100.0 * worst);
    EXPECT_LT(worst, 0.02) << "plane at " << c;  // sampling noise of the cone's cosine only
    EXPECT_NEAR(sum / (img.width * img.height) / expected, 1.0, 2e-3);
  }
}

// A wall 1 mm thick (a closed box) on the ground, a sun behind it at 30 degrees elevation and
// nothing else: the ground in its shadow (up to h / tan 30 = 1.732 m away) receives exactly
// nothing, from 0.1 mm of the wall's foot on; beyond the shadow the analytic sun value.
TEST(Analytic, NoLeakThroughAThinWall) {
  SceneBuilder b;
  const uint32_t m = b.add_lambert(glm::dvec3(1.0));
  const double t = 1e-3;
  b.add_mesh(testing::make_horizontal_quad(-10, 10, -10, 10, 0.0), m);
  b.add_mesh(testing::make_box({0.0, 0.0, -10.0}, {t, 1.0, 10.0}), m);
  scene::Environment env;
  scene::Sun sun;
  const double elevation = 30.0 * kPi / 180.0;
  sun.direction = {-std::cos(elevation), std::sin(elevation), 0.0};
  sun.angular_radius_deg = 0.5;
  sun.radiance = glm::dvec3(1e4);
  env.sun = sun;
  const Lighting lighting(env, nullptr);
  const pipeline::EmbreeScene tracer(b.scene.meshes);
  const DirectLighting integrator(b.scene, tracer, lighting);
  const double r = 0.5 * kPi / 180.0;
  const double lit = 1e4 * std::sin(r) * std::sin(r) * std::sin(elevation);
  for (double delta : {1e-4, 1e-3, 1e-2, 0.1, 0.5, 1.0, 1.6}) {
    const glm::dvec3 p{t + delta, 0.0, 0.2};
    const Estimate e = estimate_ray(integrator, p + glm::dvec3(0, 2, 0), {0, -1, 0}, 2000, 7);
    EXPECT_EQ(e.mean.x, 0.0) << "light leaked to " << delta << " m behind the wall";
  }
  const Estimate e = estimate_ray(integrator, {t + 2.0, 2.0, 0.2}, {0, -1, 0}, 2000, 8);
  EXPECT_NEAR(e.mean.x, lit, 5.0 * e.standard_error.x + 1e-9 * lit);
  // The wall's sunlit face, seen from the sun's side, gets the sun at 30 degrees from its normal.
  const glm::dvec3 face_dir{1.0, 0.0, 0.0};
  const Estimate f = estimate_ray(integrator, {-1.0, 0.5, 0.2}, face_dir, 2000, 9);
  EXPECT_NEAR(f.mean.x, 1e4 * std::sin(r) * std::sin(r) * std::cos(elevation),
              5.0 * f.standard_error.x + 1e-9);
}

}  // namespace
}  // namespace trillium::reference
