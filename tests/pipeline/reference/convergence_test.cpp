// The reference is an honest Monte Carlo estimate: its error against a converged render falls
// as 1/sqrt(spp) with independent samples and faster with Sobol points, and its image does not
// depend on the thread count.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"
#include "tests/pipeline/reference/test_scenes.h"

namespace trillium::reference {
namespace {

// A smooth sphere on a ground, lit by a noisy environment map with a hot spot and a sun:
// soft shadows, a sharp shadow, MIS between light and BRDF sampling, metal and diffuse.
pipeline::LoadedScene small_scene() {
  testing::SceneBuilder b;
  b.add_mesh(testing::make_sphere({0, 0.5, 0}, 0.5, 3, true),
             b.add_lambert(glm::dvec3(0.8, 0.6, 0.4)));
  pipeline::ResolvedMaterial metal;
  metal.desc.type = scene::MaterialType::kMetallicRoughness;
  metal.desc.base_color = glm::dvec3(0.9, 0.8, 0.5);
  metal.desc.metallic = 1.0;
  metal.desc.roughness = 0.4;
  b.scene.materials.push_back(metal);
  b.add_mesh(testing::make_sphere({0.9, 0.3, 0.4}, 0.3, 3, true),
             uint32_t(b.scene.materials.size() - 1));
  b.add_mesh(testing::make_horizontal_quad(-20, 20, -20, 20, 0.0), b.add_lambert(glm::dvec3(0.5)));
  b.scene.desc.camera.position = {-1.5, 1.6, 2.6};
  b.scene.desc.camera.target = {0.2, 0.35, 0.0};
  b.scene.desc.camera.fov_y_deg = 40.0;
  b.scene.desc.width = b.scene.desc.height = 24;
  return std::move(b.scene);
}

Lighting small_lighting() {
  auto map = std::make_shared<image::Image>(64, 32, 3);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) map->at(x, y, c) = float((y < 16 ? 1.0 : 0.2) * (0.5 + u(rng)));
  for (int c = 0; c < 3; ++c) map->at(40, 6, c) = 300.0f;
  scene::Environment env;
  scene::Sun sun;
  sun.direction = {0.4, 0.7, -0.3};
  sun.angular_radius_deg = 1.0;
  sun.radiance = glm::dvec3(2000.0);
  env.sun = sun;
  return Lighting(env, map);
}

double rmse(const image::Image& a, const image::Image& b) {
  double s = 0.0;
  size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c, ++n) s += std::pow(double(a.at(x, y, c)) - b.at(x, y, c), 2);
  return std::sqrt(s / n);
}

// The log-log slope of RMSE against a 4096-spp render at 4, 16, 64 and 256 spp.
double convergence_slope(SamplerKind sampler, double* rmse_256) {
  const pipeline::LoadedScene scene = small_scene();
  const Lighting lighting = small_lighting();
  RenderOptions o;
  o.sampler = sampler;
  o.spp = 4096;
  o.seed = 1000;
  const image::Image ref = render(scene, lighting, o);
  std::vector<double> lx, ly;
  for (int spp : {4, 16, 64, 256}) {
    o.spp = spp;
    o.seed = uint64_t(spp);
    const double e = rmse(render(scene, lighting, o), ref);
    std::printf("%s, spp %4d: RMSE %.5f\n", sampler_name(sampler), spp, e);
    lx.push_back(std::log(double(spp)));
    ly.push_back(std::log(e));
  }
  *rmse_256 = std::exp(ly.back());
  const double mx = (lx[0] + lx[1] + lx[2] + lx[3]) / 4, my = (ly[0] + ly[1] + ly[2] + ly[3]) / 4;
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  return sxy / sxx;
}

// With independent samples the error is plain Monte Carlo's: slope -0.5 +- 0.1 (the reference's
// own noise, 1/16 of the variance at 256 spp, flattens it by under 0.02). A bias would flatten
// it towards 0.
TEST(Convergence, IndependentErrorFallsAsInverseSquareRootOfSpp) {
  double at_256 = 0.0;
  const double slope = convergence_slope(SamplerKind::kIndependent, &at_256);
  std::printf("independent: log-log slope %.3f (expected -0.5 +- 0.1)\n", slope);
  EXPECT_NEAR(slope, -0.5, 0.1);
}

// Owen-scrambled Sobol points converge at least as fast (measured -0.65 on this scene, whose
// visibility edges and texels keep it from the -0.75 of smooth integrands), so a bias would
// show as a slope above -0.5; and it is below independent sampling's error at 256 spp.
TEST(Convergence, SobolErrorFallsFasterThanMonteCarlo) {
  double sobol_256 = 0.0, independent_256 = 0.0;
  const double slope = convergence_slope(SamplerKind::kOwenSobol, &sobol_256);
  convergence_slope(SamplerKind::kIndependent, &independent_256);
  std::printf("sobol: log-log slope %.3f (expected <= -0.55); RMSE at 256 spp %.5f vs %.5f\n",
              slope, sobol_256, independent_256);
  EXPECT_LE(slope, -0.55);
  EXPECT_GE(slope, -1.0);
  EXPECT_LT(sobol_256, 0.8 * independent_256);
}

// Same seed, same bits, whatever the number of threads (each pixel has its own generator).
TEST(Determinism, IdenticalImagesForAnyThreadCount) {
  const pipeline::LoadedScene scene = small_scene();
  const Lighting lighting = small_lighting();
  RenderOptions o;
  o.spp = 8;
  o.seed = 42;
  o.threads = 1;
  const image::Image a = render(scene, lighting, o);
  o.threads = 2;
  const image::Image b = render(scene, lighting, o);
  o.threads = 3;
  const image::Image c = render(scene, lighting, o);
  ASSERT_EQ(a.data.size(), b.data.size());
  EXPECT_EQ(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.data.data(), c.data.data(), a.data.size() * sizeof(float)), 0);
  // A different seed gives a different image.
  o.seed = 43;
  const image::Image d = render(scene, lighting, o);
  EXPECT_NE(std::memcmp(a.data.data(), d.data.data(), a.data.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace trillium::reference
