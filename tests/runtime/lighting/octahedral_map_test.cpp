// The equal-area octahedral map (format/conventions/octahedral_map.h) and its CPU sampler
// (runtime/lighting/octahedral_sampler.h): round trips, orientation, the equal-area property
// texel by texel, the seam rules, and filtering that is continuous across the seams.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "format/conventions/octahedral_map.h"
#include "runtime/lighting/octahedral_sampler.h"

namespace trillium::lighting {
namespace {

using conventions::octahedral_direction;
using conventions::octahedral_uv;
using conventions::octahedral_wrap;
using glm::dvec2;
using glm::dvec3;

constexpr double kPi = 3.14159265358979323846;

dvec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const dvec3 d(n(rng), n(rng), n(rng));
    const double l = glm::length(d);
    if (l > 1e-6) return d / l;
  }
}

// The directions where the map is most fragile: the axes (with signed zeros), directions near the
// poles, the horizon and the seams' planes.
std::vector<dvec3> special_directions() {
  std::vector<dvec3> dirs;
  for (double a : {1.0, -1.0}) {
    dirs.push_back({a, 0.0, 0.0});
    dirs.push_back({0.0, a, 0.0});
    dirs.push_back({0.0, 0.0, a});
    dirs.push_back({-0.0, a, -0.0});
    for (double t : {1e-12, 1e-8, 1e-4}) {
      dirs.push_back(glm::normalize(dvec3(t, a, 0.3 * t)));
      dirs.push_back(glm::normalize(dvec3(-t, a, -2 * t)));
    }
  }
  for (int k = 0; k < 64; ++k) {
    const double phi = 2 * kPi * k / 64;
    dirs.push_back({std::cos(phi), 0.0, std::sin(phi)});
    dirs.push_back({std::cos(phi), -0.0, std::sin(phi)});
    dirs.push_back(glm::normalize(dvec3(0.0, std::cos(phi), std::sin(phi))));
    dirs.push_back(glm::normalize(dvec3(std::cos(phi), std::sin(phi), -0.0)));
  }
  return dirs;
}

TEST(OctahedralMap, DirectionToUvToDirectionRoundTrips) {
  std::mt19937_64 rng(1);
  double worst = 0, worst_f = 0;
  std::vector<dvec3> dirs;
  for (int k = 0; k < 200000; ++k) dirs.push_back(random_direction(rng));
  for (const dvec3& d : special_directions()) dirs.push_back(d);
  for (const dvec3& d : dirs) {
    const dvec2 uv = octahedral_uv(d);
    ASSERT_TRUE(uv.x >= 0 && uv.x <= 1 && uv.y >= 0 && uv.y <= 1)
        << d.x << " " << d.y << " " << d.z;
    worst = std::max(worst, glm::length(octahedral_direction(uv) - d));
    const glm::vec3 df(d);
    worst_f = std::max(worst_f, double(glm::length(octahedral_direction(octahedral_uv(df)) - df)));
  }
  std::printf("direction -> uv -> direction: max error %.2e (double), %.2e (float)\n", worst,
              worst_f);
  EXPECT_LT(worst, 1e-14);
  EXPECT_LT(worst_f, 1e-6);
  // Any non-zero length is accepted.
  EXPECT_LT(
      glm::length(octahedral_uv(dvec3(3e-300, 4e-300, 0)) - octahedral_uv(dvec3(0.6, 0.8, 0))),
      1e-15);
  EXPECT_LT(glm::length(octahedral_uv(dvec3(3e200, 4e200, 0)) - octahedral_uv(dvec3(0.6, 0.8, 0))),
            1e-15);
}

// The lookup mode's taps map rotated unit vectors with octahedral_uv_of_unit, which skips the
// normalising passes. For float unit directions (random, and special_directions() with both
// signs of zero on the x axis) and for them turned by random rotations (lengths 1 +- a few ulps),
// it lands within 4e-7 of the general form in uv (measured 1.2e-7): a few ulps of u and v, well
// under the 1/256 texel of the finest map, and on the same side of every seam.
TEST(OctahedralMap, UnitDirectionsMapAsTheGeneralForm) {
  std::mt19937_64 rng(5);
  std::vector<glm::vec3> dirs;
  for (int k = 0; k < 100000; ++k) dirs.emplace_back(random_direction(rng));
  for (const dvec3& d : special_directions()) dirs.emplace_back(d);
  dirs.push_back({1.0f, -0.0f, -0.0f});
  dirs.push_back({-1.0f, -0.0f, -0.0f});
  const size_t plain = dirs.size();
  for (size_t k = 0; k < 20000; ++k) {
    const glm::dvec3 axis = random_direction(rng);
    const double angle = 2 * kPi * std::uniform_real_distribution<double>(0, 1)(rng);
    const glm::mat3 turn(glm::rotate(glm::dmat4(1.0), angle, axis));
    dirs.push_back(turn[0] * dirs[k].x + turn[1] * dirs[k].y + turn[2] * dirs[k].z);
  }
  float worst = 0.0f;
  for (size_t k = 0; k < dirs.size(); ++k) {
    const glm::vec2 general = octahedral_uv(dirs[k]);
    const glm::vec2 unit = conventions::octahedral_uv_of_unit(dirs[k]);
    worst = std::max(worst, std::max(std::fabs(unit.x - general.x), std::fabs(unit.y - general.y)));
    if (k < plain) {
      // The seams: a coordinate at 0.5 or at an edge keeps the general form's side.
      ASSERT_EQ(unit.x < 0.5f, general.x < 0.5f) << k;
      ASSERT_EQ(unit.y < 0.5f, general.y < 0.5f) << k;
    }
  }
  std::printf("unit-direction uv against the general form: max difference %.2e\n", worst);
  EXPECT_LT(worst, 4e-7f);
}

TEST(OctahedralMap, UvToDirectionToUvRoundTripsInsideTheSquare) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(1e-9, 1 - 1e-9);
  double worst = 0;
  for (int k = 0; k < 200000; ++k) {
    const dvec2 uv(u(rng), u(rng));
    const dvec3 d = octahedral_direction(uv);
    EXPECT_NEAR(glm::length(d), 1.0, 1e-15);
    worst = std::max(worst, glm::length(octahedral_uv(d) - uv));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(OctahedralMap, OrientationIsTheDocumentedOne) {
  auto near = [](dvec3 a, dvec3 b) { return glm::length(a - b) < 1e-15; };
  EXPECT_TRUE(near(octahedral_direction(dvec2(0.5, 0.5)), {0, 1, 0}));
  EXPECT_TRUE(near(octahedral_direction(dvec2(1.0, 0.5)), {1, 0, 0}));
  EXPECT_TRUE(near(octahedral_direction(dvec2(0.0, 0.5)), {-1, 0, 0}));
  EXPECT_TRUE(near(octahedral_direction(dvec2(0.5, 1.0)), {0, 0, 1}));
  EXPECT_TRUE(near(octahedral_direction(dvec2(0.5, 0.0)), {0, 0, -1}));
  for (dvec2 c : {dvec2(0, 0), dvec2(1, 0), dvec2(0, 1), dvec2(1, 1)}) {
    EXPECT_TRUE(near(octahedral_direction(c), {0, -1, 0}));
  }
  // The inner diamond is the upper hemisphere; its boundary the horizon.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 10000; ++k) {
    const dvec2 uv(u(rng), u(rng));
    const double s = 2 * uv.x - 1, t = 2 * uv.y - 1;
    const dvec3 d = octahedral_direction(uv);
    EXPECT_EQ(std::fabs(s) + std::fabs(t) < 1, d.y > 0) << uv.x << " " << uv.y;
    const double h = k / 10000.0;
    EXPECT_NEAR(octahedral_direction(dvec2((h + 1) / 2, (2 - h) / 2)).y, 0.0, 1e-15);
  }
}

// Solid angle of a spherical polygon given by its boundary points (counter-clockwise seen from
// outside), fanned from its centre direction, in long double.
long double polygon_solid_angle(const std::vector<dvec3>& boundary, const dvec3& centre) {
  long double sum = 0;
  for (size_t k = 0; k < boundary.size(); ++k) {
    const dvec3& a = centre;
    const dvec3& b = boundary[k];
    const dvec3& c = boundary[(k + 1) % boundary.size()];
    const long double det = (long double)a.x * ((long double)b.y * c.z - (long double)b.z * c.y) -
                            (long double)a.y * ((long double)b.x * c.z - (long double)b.z * c.x) +
                            (long double)a.z * ((long double)b.x * c.y - (long double)b.y * c.x);
    const long double den = 1.0L + (long double)glm::dot(a, b) + (long double)glm::dot(b, c) +
                            (long double)glm::dot(c, a);
    sum += 2.0L * std::atan2(det, den);
  }
  return sum;
}

// The texel's image on the sphere, bounded by `m` points per edge (its edges are curves; a fine
// polygon converges to the exact area as 1/m^2).
long double texel_solid_angle(int n, int i, int j, int m) {
  std::vector<dvec3> boundary;
  const double u0 = double(i) / n, v0 = double(j) / n, h = 1.0 / n;
  for (int k = 0; k < m; ++k) boundary.push_back(octahedral_direction(dvec2(u0 + h * k / m, v0)));
  for (int k = 0; k < m; ++k)
    boundary.push_back(octahedral_direction(dvec2(u0 + h, v0 + h * k / m)));
  for (int k = 0; k < m; ++k)
    boundary.push_back(octahedral_direction(dvec2(u0 + h - h * k / m, v0 + h)));
  for (int k = 0; k < m; ++k)
    boundary.push_back(octahedral_direction(dvec2(u0, v0 + h - h * k / m)));
  const dvec3 centre = octahedral_direction(dvec2(u0 + h / 2, v0 + h / 2));
  // (u, v) -> direction has determinant sign -1 against (x, y, z) -> outside normal, so the
  // boundary above runs clockwise seen from outside: flip.
  return -polygon_solid_angle(boundary, centre);
}

TEST(OctahedralMap, EveryTexelHasTheSameSolidAngle) {
  for (int n : {4, 16, 64}) {
    const double expected = conventions::octahedral_texel_solid_angle(n);
    double worst = 0;
    long double total = 0;
    const int step = n == 64 ? 3 : 1;  // at 64, every third texel (1,365 of them)
    for (int j = 0; j < n; j += step) {
      for (int i = 0; i < n; i += step) {
        // Richardson extrapolation of the 1/m^2 boundary error from m = 128 and 256.
        const long double a = texel_solid_angle(n, i, j, 128), b = texel_solid_angle(n, i, j, 256);
        const long double omega = (4 * b - a) / 3;
        total += omega;
        worst = std::max(worst, double(std::fabs(omega / expected - 1)));
      }
    }
    std::printf("N = %d: max |texel solid angle / (4 pi / N^2) - 1| = %.2e\n", n, worst);
    EXPECT_LT(worst, 1e-6) << "N = " << n;
    if (step == 1) {
      EXPECT_NEAR(double(total), 4 * kPi, 1e-6 * 4 * kPi);
    }
  }
}

TEST(OctahedralMap, EdgesFoldAboutTheirMidpointsAndWrapMirrorsThem) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 1000; ++k) {
    const double a = u(rng);
    // (1, t) ~ (1, -t) and likewise on every side, in uv terms.
    EXPECT_LT(
        glm::length(octahedral_direction(dvec2(1, a)) - octahedral_direction(dvec2(1, 1 - a))),
        1e-15);
    EXPECT_LT(
        glm::length(octahedral_direction(dvec2(0, a)) - octahedral_direction(dvec2(0, 1 - a))),
        1e-15);
    EXPECT_LT(
        glm::length(octahedral_direction(dvec2(a, 1)) - octahedral_direction(dvec2(1 - a, 1))),
        1e-15);
    EXPECT_LT(
        glm::length(octahedral_direction(dvec2(a, 0)) - octahedral_direction(dvec2(1 - a, 0))),
        1e-15);
    // Points just inside the edge on either side of the fold are neighbours on the sphere
    // (away from the corners, where the map's derivatives grow).
    const double e = 1e-7, b = 0.05 + 0.9 * a;
    EXPECT_LT(glm::length(octahedral_direction(dvec2(1 - e, b)) -
                          octahedral_direction(dvec2(1 - e, 1 - b))),
              50 * e);
  }
  // The wrapped neighbour of every out-of-square texel is the texel whose centre is the
  // out-of-square centre reflected across the edge (u -> 2 - u etc.), the same direction.
  for (int n : {1, 2, 8}) {
    for (int j = -1; j <= n; ++j) {
      for (int i = -1; i <= n; ++i) {
        if (i >= 0 && i < n && j >= 0 && j < n) {
          EXPECT_EQ(octahedral_wrap({i, j}, n), glm::ivec2(i, j));
          continue;
        }
        dvec2 c((i + 0.5) / n, (j + 0.5) / n);
        // Reflect across the edges crossed: x beyond an edge mirrors in x and flips y, etc.
        if (c.x < 0) c = {-c.x, 1 - c.y};
        if (c.x > 1) c = {2 - c.x, 1 - c.y};
        if (c.y < 0) c = {1 - c.x, -c.y};
        if (c.y > 1) c = {1 - c.x, 2 - c.y};
        const glm::ivec2 w = octahedral_wrap({i, j}, n);
        ASSERT_TRUE(w.x >= 0 && w.x < n && w.y >= 0 && w.y < n);
        EXPECT_NEAR((w.x + 0.5) / n, c.x, 1e-15) << n << ": " << i << ", " << j;
        EXPECT_NEAR((w.y + 0.5) / n, c.y, 1e-15) << n << ": " << i << ", " << j;
      }
    }
  }
  EXPECT_EQ(octahedral_wrap({-1, -1}, 8), glm::ivec2(7, 7));
  EXPECT_EQ(octahedral_wrap({8, -1}, 8), glm::ivec2(0, 7));
}

OctahedralMipChain random_chain(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> v(0.1f, 10.0f);
  std::vector<glm::vec3> base(size_t(n) * n);
  for (auto& t : base) t = {v(rng), v(rng), v(rng)};
  return OctahedralMipChain::from_base(n, base);
}

TEST(OctahedralSampler, MipTexelsAreMeansOfTheirChildren) {
  const OctahedralMipChain c = random_chain(16, 5);
  ASSERT_EQ(c.levels(), 5);
  EXPECT_EQ(c.size(4), 1);
  glm::dvec3 total(0.0);
  for (const glm::vec3& t : c.level(0)) total += glm::dvec3(t);
  total /= 256.0;
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(c.level(4)[0][ch], total[ch], 1e-5 * total[ch]);
  EXPECT_NEAR(
      c.texel(1, 3, 2).x,
      (c.texel(0, 6, 4).x + c.texel(0, 7, 4).x + c.texel(0, 6, 5).x + c.texel(0, 7, 5).x) / 4,
      1e-5);
  EXPECT_THROW(OctahedralMipChain::from_base(12, std::vector<glm::vec3>(144)),
               std::invalid_argument);
}

TEST(OctahedralSampler, FilteringReproducesTexelsAndConstants) {
  const OctahedralMipChain c = random_chain(32, 6);
  for (int m = 0; m < c.levels(); ++m) {
    const int n = c.size(m);
    for (int j = 0; j < n; j += 3) {
      for (int i = 0; i < n; i += 3) {
        const glm::vec2 centre((i + 0.5f) / n, (j + 0.5f) / n);
        EXPECT_EQ(c.bilinear(m, centre), c.texel(m, i, j));
        EXPECT_EQ(c.trilinear(centre, float(m)), c.texel(m, i, j));
      }
    }
  }
  std::vector<glm::vec3> constant(32 * 32, glm::vec3(2.5f, 0.5f, 1.0f));
  const OctahedralMipChain k = OctahedralMipChain::from_base(32, constant);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(0, 1), l(-2, 8);
  for (int t = 0; t < 2000; ++t) {
    const glm::vec3 v = k.trilinear({u(rng), u(rng)}, l(rng));
    EXPECT_NEAR(v.x, 2.5f, 2e-6f);
    EXPECT_NEAR(v.y, 0.5f, 1e-6f);
  }
  EXPECT_EQ(k.trilinear({0, 0}, 0), glm::vec3(2.5f, 0.5f, 1.0f));
  // lod: texels of mip m have solid angle 4 pi 4^m / N^2.
  EXPECT_NEAR(c.lod(float(4 * kPi / (32 * 32))), 0.0f, 1e-6f);
  EXPECT_NEAR(c.lod(float(4 * kPi / (32 * 32) * 16)), 2.0f, 1e-6f);
  EXPECT_NEAR(c.lod(float(4 * kPi)), 5.0f, 1e-6f);
}

// Bilinear filtering is continuous across the seams: the two sides of an edge fold meet.
TEST(OctahedralSampler, FilteringIsContinuousAcrossSeamsAndCorners) {
  const OctahedralMipChain c = random_chain(16, 8);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  const float e = 1e-6f;
  for (int m = 0; m < c.levels(); ++m) {
    float worst = 0;
    for (int k = 0; k < 500; ++k) {
      const float a = u(rng);
      const glm::vec3 pairs[][2] = {
          {c.bilinear(m, {1 - e, a}), c.bilinear(m, {1 - e, 1 - a})},
          {c.bilinear(m, {e, a}), c.bilinear(m, {e, 1 - a})},
          {c.bilinear(m, {a, 1 - e}), c.bilinear(m, {1 - a, 1 - e})},
          {c.bilinear(m, {a, e}), c.bilinear(m, {1 - a, e})},
      };
      for (const auto& p : pairs) worst = std::max(worst, glm::length(p[0] - p[1]));
    }
    EXPECT_LT(worst, 1e-3f) << "mip " << m;
    // The four corners are one point (-Y).
    const glm::vec3 c00 = c.bilinear(m, {0, 0});
    for (glm::vec2 q : {glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1, 1)}) {
      EXPECT_LT(glm::length(c.bilinear(m, q) - c00), 1e-5f) << "mip " << m;
    }
  }
}

}  // namespace
}  // namespace trillium::lighting
