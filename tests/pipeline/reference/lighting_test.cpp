// The distant lighting: the environment convention of docs/design.md §1, the piecewise-constant
// texel distribution (chi-square over texels and inside a texel), its density, and the sun.
#include "pipeline/reference/lighting.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/conventions/environment_mapping.h"
#include "pipeline/reference/piecewise_constant.h"
#include "tests/pipeline/brdf/statistics.h"

namespace trillium::reference {
namespace {

using conventions::kPi;

std::shared_ptr<const image::Image> random_map(int w, int h, uint64_t seed) {
  auto img = std::make_shared<image::Image>(w, h, 3);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (float& v : img->data) v = float(u(rng) * u(rng));
  // A hot spot and a black region, so the distribution has both extremes.
  img->at(w / 3, h / 4, 0) = img->at(w / 3, h / 4, 1) = img->at(w / 3, h / 4, 2) = 200.0f;
  for (int x = 0; x < w / 4; ++x)
    for (int c = 0; c < 3; ++c) img->at(x, h - 1, c) = 0.0f;
  return img;
}

TEST(Distribution1D, SamplesProportionallyAndSkipsZeros) {
  const Distribution1D d({0.0, 1.0, 0.0, 3.0, 0.0});
  EXPECT_DOUBLE_EQ(d.total(), 4.0);
  EXPECT_DOUBLE_EQ(d.probability(3), 0.75);
  std::vector<int> count(5, 0);
  for (int i = 0; i < 1000; ++i) {
    double r;
    const size_t k = d.sample((i + 0.5) / 1000.0, &r);
    ++count[k];
    ASSERT_GE(r, 0.0);
    ASSERT_LT(r, 1.0);
  }
  EXPECT_EQ(count[0] + count[2] + count[4], 0);
  EXPECT_EQ(count[1], 250);
  EXPECT_EQ(count[3], 750);
  EXPECT_EQ(d.sample(std::nextafter(1.0, 0.0)), 3u);
  EXPECT_THROW(Distribution1D({1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(Distribution1D({1.0, NAN}), std::invalid_argument);
}

// docs/design.md §1: the map's centre faces +X, u = 0.75 faces +Z, the top row is +Y; a rotation
// phi looks the map up at R_y(phi) d.
TEST(EnvironmentMap, FollowsTheConvention) {
  const int w = 64, h = 32;
  auto img = std::make_shared<image::Image>(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      img->at(x, y, 0) = float(x);
      img->at(x, y, 1) = float(y);
      img->at(x, y, 2) = 1.0f;
    }
  const EnvironmentMap m(img, 0.0, 2.0);
  EXPECT_EQ(m.radiance({1, 0.01, 0}), glm::dvec3(2.0 * 32, 2.0 * 15, 2.0));  // centre: +X
  EXPECT_EQ(m.radiance({0, 0.01, 1}), glm::dvec3(2.0 * 48, 2.0 * 15, 2.0));  // u = 0.75: +Z
  EXPECT_EQ(m.radiance({0.01, 1, 0.01}).y, 0.0);                             // top row: +Y
  EXPECT_EQ(m.radiance({0.01, -1, 0.01}).y, 2.0 * (h - 1));                  // bottom: -Y
  // Rotation by 90 degrees: the radiance seen towards +X is the map's value at R_y(90) (+X)
  // = -Z (u = 0.25).
  const EnvironmentMap r(img, 90.0, 1.0);
  EXPECT_EQ(r.radiance({1, 0.01, 0}).x, 16.0);
  const glm::dvec3 d = glm::normalize(glm::dvec3(0.3, 0.2, 0.5));
  EXPECT_EQ(r.radiance(d), m.radiance(conventions::rotate_y(d, 90.0)) / 2.0);
}

// Chi-square over the texels: each texel drawn with probability weight / total, where the
// weights are the compensated values times exact texel solid angles; and a sampled direction's
// density is that probability over the texel's solid angle.
TEST(EnvironmentMap, TexelSamplingMatchesTheDistribution) {
  const int w = 32, h = 16;
  auto img = random_map(w, h, 3);
  const EnvironmentMap m(img, 37.0, 1.5);
  // The weights as the header defines them, computed here independently.
  std::vector<double> weight(size_t(w) * h);
  double integral = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::dvec3 c = 1.5 * glm::dvec3(img->at(x, y, 0), img->at(x, y, 1), img->at(x, y, 2));
      integral += (c.x + c.y + c.z) / 3.0 * conventions::equirect_texel_solid_angle(y, w, h);
    }
  const double mean = integral / (4.0 * kPi);
  EXPECT_NEAR(m.mean(), mean, 1e-12 * mean);
  double total = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::dvec3 c = 1.5 * glm::dvec3(img->at(x, y, 0), img->at(x, y, 1), img->at(x, y, 2));
      weight[size_t(y) * w + x] = std::max(0.0, (c.x + c.y + c.z) / 3.0 - mean) *
                                  conventions::equirect_texel_solid_angle(y, w, h);
      total += weight[size_t(y) * w + x];
    }
  const int n = 400000;
  std::vector<double> count(weight.size(), 0.0);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_pdf = 0.0;
  for (int i = 0; i < n; ++i) {
    const glm::dvec2 uv{u(rng), u(rng)};
    const glm::dvec3 d = m.sample(uv, u(rng));
    ASSERT_NEAR(glm::length(d), 1.0, 1e-12);
    int x, y;
    m.texel(d, &x, &y);
    const double p = weight[size_t(y) * w + x] / total;
    ASSERT_GT(p, 0.0) << "sampled a texel of zero weight";
    worst_pdf = std::max(
        worst_pdf, std::abs(m.pdf(d) * conventions::equirect_texel_solid_angle(y, w, h) / p - 1.0));
    count[size_t(y) * w + x] += 1.0;
  }
  EXPECT_LT(worst_pdf, 1e-12);
  double chi2 = 0.0, pooled_o = 0.0, pooled_e = 0.0;
  int cells = 0;
  for (size_t i = 0; i < weight.size(); ++i) {
    const double e = n * weight[i] / total;
    if (e < 5.0) {
      pooled_o += count[i];
      pooled_e += e;
      continue;
    }
    chi2 += (count[i] - e) * (count[i] - e) / e;
    ++cells;
  }
  if (pooled_e >= 5.0) chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e, ++cells;
  const double p_value = testing::chi2_survival(chi2, cells - 1);
  EXPECT_GT(p_value, 0.001) << "chi2 " << chi2 << " over " << cells << " cells";
}

// Inside a texel the direction is uniform in solid angle: 8 x 8 sub-bins in (phi, cos theta)
// of the hot texel, equal expected counts.
TEST(EnvironmentMap, UniformInsideTheTexel) {
  const int w = 32, h = 16;
  auto img = random_map(w, h, 4);
  const EnvironmentMap m(img, 0.0, 1.0);
  const int hx = w / 3, hy = h / 4;
  const double c0 = std::cos(kPi * hy / h), c1 = std::cos(kPi * (hy + 1) / h);
  std::vector<double> count(64, 0.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int in = 0;
  for (int i = 0; i < 400000; ++i) {
    const glm::dvec2 ur{u(rng), u(rng)};
    const glm::dvec3 d = m.sample(ur, u(rng));
    int x, y;
    m.texel(d, &x, &y);
    if (x != hx || y != hy) continue;
    const glm::dvec2 uv = conventions::equirect_uv(d);
    const int bu = std::clamp(int((uv.x * w - hx) * 8), 0, 7);
    const int bc = std::clamp(int((c0 - d.y) / (c0 - c1) * 8), 0, 7);
    count[bc * 8 + bu] += 1.0;
    ++in;
  }
  ASSERT_GT(in, 50000);
  double chi2 = 0.0;
  for (double c : count) chi2 += (c - in / 64.0) * (c - in / 64.0) / (in / 64.0);
  EXPECT_GT(testing::chi2_survival(chi2, 63), 0.001) << chi2;
}

// The mixture's density integrates to 1 over the sphere: by texels (the map part is
// constant on each) plus the sun's cone.
TEST(Lighting, DensityIntegratesToOne) {
  scene::Environment env;
  env.rotation_deg = 12.0;
  env.constant = glm::dvec3(0.1, 0.2, 0.3);
  scene::Sun sun;
  sun.direction = glm::normalize(glm::dvec3(0.3, 0.8, -0.2));
  sun.angular_radius_deg = 20.0;  // wide, so the grid below resolves its rim
  sun.radiance = glm::dvec3(5.0);
  env.sun = sun;
  const Lighting l(env, random_map(32, 16, 6));
  // The map part alone, exactly: its density is constant on each texel.
  const EnvironmentMap& m = *l.map();
  double texels = 0.0;
  for (int y = 0; y < m.height(); ++y)
    for (int x = 0; x < m.width(); ++x) {
      const double u = (x + 0.5) / m.width(), v = (y + 0.5) / m.height();
      texels += m.pdf(conventions::rotate_y(conventions::equirect_direction(u, v), -12.0)) *
                conventions::equirect_texel_solid_angle(y, m.width(), m.height());
    }
  EXPECT_NEAR(texels, 1.0, 1e-12);
  // The mixture: a midpoint rule on k x k points per texel (uniform in cos theta and phi
  // inside it), exact for the map part and resolving the sun's rim to ~1e-4.
  const int k = 48;
  double s = 0.0;
  for (int y = 0; y < m.height(); ++y) {
    const double z0 = std::cos(kPi * y / m.height()), z1 = std::cos(kPi * (y + 1) / m.height());
    const double cell = conventions::equirect_texel_solid_angle(y, m.width(), m.height()) / (k * k);
    for (int x = 0; x < m.width(); ++x)
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          const double z = z0 + (z1 - z0) * (i + 0.5) / k;
          const double phi = 2.0 * kPi * ((x + (j + 0.5) / k) / m.width() - 0.5);
          const double r = std::sqrt(1.0 - z * z);
          s +=
              cell * l.pdf(conventions::rotate_y({r * std::cos(phi), z, r * std::sin(phi)}, -12.0));
        }
  }
  EXPECT_NEAR(s, 1.0, 1e-3);
  // Every sample's density is the mixture density at its direction, and it carries L(d).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec2 uv{u(rng), u(rng)}, aux{u(rng), u(rng)};
    const LightSample ls = l.sample(uv, aux);
    ASSERT_GT(ls.pdf, 0.0);
    ASSERT_DOUBLE_EQ(ls.pdf, l.pdf(ls.direction));
    ASSERT_EQ(ls.radiance, l.radiance(ls.direction));
  }
}

// A sun of angular radius r and radiance L gives irradiance pi sin^2(r) L cos(theta) on a
// surface whose normal is theta from it (the cone lying above the surface); sampled estimate
// against that, and the radiance inside and outside the cone.
TEST(Lighting, SunDiskIrradiance) {
  scene::Environment env;
  scene::Sun sun;
  sun.direction = glm::normalize(glm::dvec3(1.0, 2.0, 0.5));
  sun.angular_radius_deg = 0.5;
  sun.radiance = glm::dvec3(1000.0, 2000.0, 3000.0);
  env.sun = sun;
  const Lighting l(env, nullptr);
  const double r = 0.5 * kPi / 180.0;
  EXPECT_EQ(l.radiance(sun.direction), sun.radiance);
  EXPECT_EQ(l.radiance(glm::normalize(sun.direction + glm::dvec3(0, 0, 0.02))), glm::dvec3(0.0));
  const glm::dvec3 n = glm::normalize(glm::dvec3(0.2, 1.0, 0.1));
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  glm::dvec3 e(0.0), e2(0.0);
  const int count = 100000;
  for (int i = 0; i < count; ++i) {
    const glm::dvec2 uv{u(rng), u(rng)}, aux{u(rng), u(rng)};
    const LightSample ls = l.sample(uv, aux);
    ASSERT_LE(1.0 - glm::dot(ls.direction, sun.direction), 1.0 - std::cos(r) + 1e-15);
    const glm::dvec3 v = ls.radiance * glm::dot(ls.direction, n) / ls.pdf;
    e += v;
    e2 += v * v;
  }
  e /= double(count);
  const glm::dvec3 se = glm::sqrt(glm::max(e2 / double(count) - e * e, 0.0) / double(count));
  const glm::dvec3 expected =
      kPi * std::sin(r) * std::sin(r) * glm::dot(n, sun.direction) * sun.radiance;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(e[c], expected[c], 5.0 * se[c]);
    EXPECT_LT(se[c], 1e-4 * expected[c]);  // the cosine barely varies over a 0.5 degree disk
  }
}

// A constant environment is left to BRDF sampling (its compensated weight is zero).
TEST(Lighting, ConstantIsNotLightSampled) {
  scene::Environment env;
  env.constant = glm::dvec3(1.0);
  const Lighting l(env, nullptr);
  EXPECT_FALSE(l.has_power());
  EXPECT_EQ(l.pdf({0, 1, 0}), 0.0);
  EXPECT_EQ(l.radiance({0.3, -0.9, 0.1}), glm::dvec3(1.0));
}

}  // namespace
}  // namespace trillium::reference
