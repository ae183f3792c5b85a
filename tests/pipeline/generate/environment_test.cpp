// Generated environment maps: the direction map states docs/design.md §1 at the axes, the sun-sky
// map carries the sun disk's exact power at any resolution, and the streaming writer's bytes do
// not depend on threads or block size, and an interrupted write leaves nothing behind.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/image/image.h"
#include "pipeline/generate/environment_maps.h"
#include "pipeline/generate/environment_writer.h"
#include "tests/pipeline/generate/test_util.h"

namespace trillium::generate {
namespace {

constexpr double kPi = 3.14159265358979323846;

image::Image write_and_read(const std::filesystem::path& f, int w, int h, const RowFill& fill,
                            const StreamOptions& o = {}) {
  write_environment_exr(f, w, h, fill, {{"generator", "test"}}, o);
  return image::read_image(f);
}

glm::dvec3 texel(const image::Image& m, int col, int row) {
  return {m.at(col, row, 0), m.at(col, row, 1), m.at(col, row, 2)};
}

void expect_near(const glm::dvec3& got, const glm::dvec3& want, double tol, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol) << what << ", channel " << c;
}

// The texels that hold the axes, with literal expected colours (no formula shared with the
// generator): the centre is +X, u = 0.75 is +Z, u = 0.25 is -Z, u = 0 is -X, the top row +Y.
TEST(DirectionMap, AxesWhereDesignPutsThem) {
  testing::TempDir dir;
  const int w = 128, h = 64;
  const image::Image m = write_and_read(dir / "d.exr", w, h, direction_map(w, h));
  ASSERT_EQ(m.width, w);
  ASSERT_EQ(m.height, h);
  // Texel centres sit half a texel (pi / h) from the exact axis direction in both angles;
  // 0.5 |d - axis| is then at most 0.5 * (pi / h) * sqrt(2) / ... < 0.04 here.
  const double tol = 0.5 * (kPi / h) * 1.5;
  const int eq = h / 2;  // the row just below the equator
  expect_near(texel(m, w / 2, eq), {1.0, 0.5, 0.5}, tol, "+X at the centre");
  expect_near(texel(m, 3 * w / 4, eq), {0.5, 0.5, 1.0}, tol, "+Z at u = 0.75");
  expect_near(texel(m, w / 4, eq), {0.5, 0.5, 0.0}, tol, "-Z at u = 0.25");
  expect_near(texel(m, 0, eq), {0.0, 0.5, 0.5}, tol, "-X at u = 0");
  expect_near(texel(m, w - 1, eq), {0.0, 0.5, 0.5}, tol, "-X at u = 1");
  for (int col = 0; col < w; col += 17) {
    expect_near(texel(m, col, 0), {0.5, 1.0, 0.5}, 0.5 * kPi / h, "+Y on the top row");
    expect_near(texel(m, col, h - 1), {0.5, 0.0, 0.5}, 0.5 * kPi / h, "-Y on the bottom row");
  }
  // Every texel is 0.5 + 0.5 d for a unit d.
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col)
      EXPECT_NEAR(glm::length(2.0 * texel(m, col, row) - 1.0), 1.0, 1e-6);
}

TEST(ConstantMap, EveryTexel) {
  testing::TempDir dir;
  const image::Image m = write_and_read(dir / "c.exr", 3, 1, constant_map(3, 1, {0.25, 2.0, 7}));
  for (int col = 0; col < 3; ++col) expect_near(texel(m, col, 0), {0.25, 2.0, 7.0}, 0, "texel");
  const image::Image one = write_and_read(dir / "one.exr", 1, 1, constant_map(1, 1, {1, 1, 1}));
  EXPECT_EQ(one.width, 1);
  EXPECT_EQ(one.height, 1);
  EXPECT_THROW(constant_map(4, 2, {-1, 0, 0}), std::invalid_argument);
  EXPECT_THROW(constant_map(0, 2, {1, 1, 1}), std::invalid_argument);
}

TEST(SunDirection, AzimuthFollowsTheMapsU) {
  expect_near(sun_direction(0, 0), {1, 0, 0}, 1e-12, "azimuth 0: +X");
  expect_near(sun_direction(0, 90), {0, 0, 1}, 1e-12, "azimuth 90: +Z");
  expect_near(sun_direction(90, 37), {0, 1, 0}, 1e-12, "elevation 90: +Y");
  expect_near(sun_direction(30, 0), {std::sqrt(3.0) / 2, 0.5, 0}, 1e-12, "elevation 30");
}

struct SunCase {
  int width, height;
  double elevation, azimuth, radius, ratio;
};

class SunSkyPower : public ::testing::TestWithParam<SunCase> {};

// The map's integral of (texel - sky) over the sphere, sum of (texel - sky) * exact texel solid
// angle, is the disk's power L_sun * 2 pi (1 - cos r); its power-weighted mean direction is the
// sun's. Texels the disk cannot touch hold the sky exactly.
TEST_P(SunSkyPower, MatchesTheDisk) {
  const SunCase p = GetParam();
  testing::TempDir dir;
  SunSky s;
  s.sky = {0.5, 1.0, 2.0};
  s.elevation_deg = p.elevation;
  s.azimuth_deg = p.azimuth;
  s.radius_deg = p.radius;
  s.ratio = p.ratio;
  const image::Image m =
      write_and_read(dir / "s.exr", p.width, p.height, sun_sky_map(p.width, p.height, s));
  const glm::dvec3 sun = sun_direction(p.elevation, p.azimuth);
  const double r = p.radius * kPi / 180.0;
  glm::dvec3 power(0.0), centroid(0.0);
  int touched = 0;
  for (int row = 0; row < p.height; ++row) {
    const double t0 = kPi * row / p.height, t1 = kPi * (row + 1) / p.height;
    const double omega = (2.0 * kPi / p.width) * (std::cos(t0) - std::cos(t1));
    for (int col = 0; col < p.width; ++col) {
      const glm::dvec3 v = texel(m, col, row);
      const glm::dvec3 excess = v - s.sky;
      // float storage: the sky itself rounds to the float nearest.
      if (glm::length(excess) <= 1e-6 * glm::length(v)) continue;
      ++touched;
      power += excess * omega;
      const double phi = 2.0 * kPi * ((col + 0.5) / p.width - 0.5),
                   th = kPi * (row + 0.5) / p.height;
      centroid +=
          excess.x * omega *
          glm::dvec3(std::sin(th) * std::cos(phi), std::cos(th), std::sin(th) * std::sin(phi));
    }
  }
  const glm::dvec3 want = s.sun_radiance() * (2.0 * kPi * (1.0 - std::cos(r)));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(power[c] / want[c], 1.0, 2e-4) << "channel " << c << ", " << touched << " texels";
  const double texel_angle = kPi / p.height;
  EXPECT_LT(std::acos(std::min(1.0, glm::dot(glm::normalize(centroid), sun))),
            std::max(texel_angle, r) * 0.75)
      << "the sun's power is not centred on its direction";
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, SunSkyPower,
    ::testing::Values(SunCase{1024, 512, 30, 0, 0.5, 1e5},    // default: sun over ~2 texels
                      SunCase{2048, 1024, 30, 0, 0.25, 1e6},  // the stability case, sharp
                      SunCase{256, 128, 45, 200, 0.25, 1e6},  // sun much smaller than a texel
                      SunCase{64, 32, 10, -180, 0.25, 1e6},   // on the u = 0 / 1 seam
                      SunCase{512, 256, 90, 0, 0.5, 1e4},     // at the zenith
                      SunCase{512, 256, 88.2, 30, 2.0, 1e3},  // a wide disk over the pole
                      SunCase{512, 256, 0, 90, 5.0, 10}));    // on the horizon, large

TEST(SunSky, RejectsParametersOutOfRange) {
  SunSky s;
  s.radius_deg = 0;
  EXPECT_THROW(sun_sky_map(8, 4, s), std::invalid_argument);
  s = {};
  s.elevation_deg = 91;
  EXPECT_THROW(sun_sky_map(8, 4, s), std::invalid_argument);
  s = {};
  s.ratio = -1;
  EXPECT_THROW(sun_sky_map(8, 4, s), std::invalid_argument);
  s = {};
  s.sky = {1, -0.1, 1};
  EXPECT_THROW(sun_sky_map(8, 4, s), std::invalid_argument);
}

TEST(DiskCoverage, InsideOutsideAndHalf) {
  const glm::dvec3 sun = sun_direction(0.0, 0.0);  // +X: the map's centre
  // On a 64 x 32 map +X is the corner (u, v) = (0.5, 0.5) shared by four texels: a small disk
  // there puts a quarter of its solid angle in each.
  const double r = 1.0 * kPi / 180.0;
  double sum = 0.0;
  for (int col : {31, 32})
    for (int row : {15, 16}) {
      const double f = disk_coverage(col, row, 64, 32, sun, r);
      sum += f;
      const double texel_omega =
          (2.0 * kPi / 64) * (std::cos(kPi * 15 / 32) - std::cos(kPi * 16 / 32));
      EXPECT_NEAR(f * texel_omega, 0.25 * 2.0 * kPi * (1.0 - std::cos(r)), 2e-3 * texel_omega);
    }
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(disk_coverage(0, 0, 64, 32, sun, r), 0.0);
  // A disk far larger than the texel covers it completely.
  EXPECT_EQ(disk_coverage(32, 15, 64, 32, sun, 30.0 * kPi / 180.0), 1.0);
}

TEST(StreamingWriter, SameBytesForAnyThreadsAndBlockSize) {
  testing::TempDir dir;
  SunSky s;
  s.radius_deg = 3.0;
  const RowFill fill = sun_sky_map(200, 100, s);
  std::string first;
  for (const auto& [threads, block] : {std::pair{1, 64}, {2, 64}, {2, 1}, {1, 7}, {2, 1000}}) {
    StreamOptions o;
    o.threads = threads;
    o.rows_per_block = block;
    int last = 0;
    o.progress = [&](int rows) {
      EXPECT_GT(rows, last);
      last = rows;
    };
    const auto f = dir / ("m" + std::to_string(threads) + "_" + std::to_string(block) + ".exr");
    write_environment_exr(f, 200, 100, fill, {{"generator", "test"}}, o);
    EXPECT_EQ(last, 100);
    const std::string bytes = testing::slurp(f);
    if (first.empty()) first = bytes;
    EXPECT_EQ(bytes, first) << "threads " << threads << ", block " << block;
  }
}

TEST(StreamingWriter, AFailingRowLeavesNoFile) {
  testing::TempDir dir;
  const RowFill fill = [](int row, std::span<float> rgb) {
    if (row == 70) throw std::runtime_error("row 70 failed");
    for (float& v : rgb) v = 1.0f;
  };
  StreamOptions o;
  o.rows_per_block = 16;
  EXPECT_THROW(write_environment_exr(dir / "x.exr", 64, 100, fill, {}, o), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "a partial or temporary file survived";
  EXPECT_THROW(write_environment_exr(dir / "y.exr", 0, 10, fill), std::invalid_argument);
}

}  // namespace
}  // namespace trillium::generate
