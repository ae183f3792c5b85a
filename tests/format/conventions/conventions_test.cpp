// The conventions of docs/design.md §1, checked against the lead's header-only
// format/conventions/{camera,environment_mapping}.h and against independent statements of the
// same conventions: Blender's equirectangular lookup (Cycles' direction_to_equirectangular with
// the default range) after the glTF importer's axis change, three.js's equirectUv, and the
// camera formula written out by hand.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/conventions/camera.h"
#include "format/conventions/environment_mapping.h"

namespace trillium::conventions {
namespace {

constexpr double kEps = 1e-12;
constexpr double kTwoPi = 2 * std::numbers::pi;

double dist(glm::dvec3 a, glm::dvec3 b) {
  return glm::length(a - b);
}

// Blender (X, Y, Z) = glTF (x, -z, y).
glm::dvec3 to_blender(glm::dvec3 d) {
  return {d.x, -d.z, d.y};
}
glm::dvec3 from_blender(glm::dvec3 b) {
  return {b.x, b.z, -b.y};
}

// Cycles' direction_to_equirectangular (range (-2 pi, pi, -pi, pi)): u = (atan2(y, x) - pi) /
// (-2 pi), v = (acos(z) - pi) / (-pi), with v = 0 at the bottom of the image; returned here with
// v measured from the top, as the file is stored.
glm::dvec2 blender_equirect_uv_from_top(glm::dvec3 b) {
  b = glm::normalize(b);
  const double u = (std::atan2(b.y, b.x) - std::numbers::pi) / -kTwoPi;
  const double v_bottom = (std::acos(b.z) - std::numbers::pi) / -std::numbers::pi;
  return {u, 1.0 - v_bottom};
}

// three.js equirectUv: u = atan(z, x) / 2pi + 0.5, v = asin(y) / pi + 0.5 (v = 1 at the top).
glm::dvec2 threejs_equirect_uv_from_top(glm::dvec3 d) {
  d = glm::normalize(d);
  return {std::atan2(d.z, d.x) / kTwoPi + 0.5, 1.0 - (std::asin(d.y) / std::numbers::pi + 0.5)};
}

// u wraps at 0 = 1 (the -X seam).
double u_distance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 1.0 - d);
}

std::vector<glm::dvec3> random_directions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::vector<glm::dvec3> out;
  for (int i = 0; i < n; ++i) out.push_back(glm::normalize(glm::dvec3(g(rng), g(rng), g(rng))));
  return out;
}

TEST(EnvironmentMapping, CardinalDirections) {
  EXPECT_NEAR(glm::length(equirect_uv({1, 0, 0}) - glm::dvec2(0.5, 0.5)), 0, kEps);  // centre: +X
  EXPECT_NEAR(glm::length(equirect_uv({0, 0, 1}) - glm::dvec2(0.75, 0.5)), 0,
              kEps);  // u = 0.75: +Z
  EXPECT_NEAR(glm::length(equirect_uv({0, 0, -1}) - glm::dvec2(0.25, 0.5)), 0, kEps);
  EXPECT_NEAR(u_distance(equirect_uv({-1, 0, 0}).x, 0.0), 0, kEps);  // the seam is -X
  EXPECT_NEAR(equirect_uv({0, 1, 0}).y, 0.0, kEps);                  // top row: +Y
  EXPECT_NEAR(equirect_uv({0, -1, 0}).y, 1.0, kEps);
  // Not normalised input gives the same answer.
  EXPECT_NEAR(glm::length(equirect_uv({0, 0, 7}) - glm::dvec2(0.75, 0.5)), 0, kEps);
}

TEST(EnvironmentMapping, TexelsOfAStoredMap) {
  const int w = 64, h = 32;
  int col = -1, row = -1;
  // Just above and to the +Z side of +X: the texel right of and above the centre.
  equirect_texel(glm::normalize(glm::dvec3(1, 1e-3, 1e-3)), w, h, &col, &row);
  EXPECT_EQ(col, w / 2);
  EXPECT_EQ(row, h / 2 - 1);
  equirect_texel({0, 1, 0}, w, h, &col, &row);
  EXPECT_EQ(row, 0);  // top row of the file
  equirect_texel({0, -1, 0}, w, h, &col, &row);
  EXPECT_EQ(row, h - 1);  // clamped, not out of range
  equirect_texel(glm::normalize(glm::dvec3(1e-3, 0.01, 1)), w, h, &col, &row);
  EXPECT_EQ(col, 3 * w / 4 - 1);  // +Z is the left edge of column 3w/4; slightly towards +X
  // Texel solid angles cover the sphere once.
  double total = 0;
  for (int r = 0; r < h; ++r) total += w * equirect_texel_solid_angle(r, w, h);
  EXPECT_NEAR(total, 4 * std::numbers::pi, 1e-12);
}

TEST(EnvironmentMapping, InverseAndAgreementWithBlenderAndThreeJs) {
  for (const glm::dvec3& d : random_directions(2000, 1)) {
    const glm::dvec2 uv = equirect_uv(d);
    EXPECT_LT(dist(equirect_direction(uv.x, uv.y), d), 1e-12);
    const glm::dvec2 b = blender_equirect_uv_from_top(to_blender(d));
    EXPECT_LT(u_distance(uv.x, b.x), 1e-12);
    EXPECT_NEAR(uv.y, b.y, 1e-12);
    const glm::dvec2 t = threejs_equirect_uv_from_top(d);
    EXPECT_LT(u_distance(uv.x, t.x), 1e-12);
    EXPECT_NEAR(uv.y, t.y, 1e-9);  // asin loses digits near the poles
  }
}

TEST(EnvironmentMapping, RotationSign) {
  // Right-hand rule about +Y: +X turns to -Z, +Z turns to +X.
  EXPECT_LT(dist(rotate_y({1, 0, 0}, 90), {0, 0, -1}), kEps);
  EXPECT_LT(dist(rotate_y({0, 0, 1}, 90), {1, 0, 0}), kEps);
  EXPECT_LT(dist(rotate_y({0, 1, 0}, 37), {0, 1, 0}), kEps);
  // So with phi = 90 the view towards +X sees the map at -Z: u = 0.25.
  EXPECT_NEAR(equirect_uv(rotate_y({1, 0, 0}, 90)).x, 0.25, kEps);
  // The same as Blender's Mapping node (Point) Z rotation on the environment vector: R_z(phi)
  // by the right-hand rule about Blender +Z (= glTF +Y).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-360, 360);
  for (const glm::dvec3& d : random_directions(200, 2)) {
    const double phi = angle(rng);
    const double a = phi * std::numbers::pi / 180;
    const glm::dvec3 b = to_blender(d);
    const glm::dvec3 rotated(std::cos(a) * b.x - std::sin(a) * b.y,
                             std::sin(a) * b.x + std::cos(a) * b.y, b.z);
    EXPECT_LT(dist(rotate_y(d, phi), from_blender(rotated)), 1e-12);
  }
}

TEST(Camera, FrameLooksDownMinusZWithRightPlusX) {
  const CameraFrame c = make_camera({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60, 200, 100);
  EXPECT_LT(dist(c.forward, {0, 0, -1}), kEps);
  EXPECT_LT(dist(c.right, {1, 0, 0}), kEps);  // f x up
  EXPECT_LT(dist(c.up, {0, 1, 0}), kEps);     // r x f
  EXPECT_NEAR(c.tan_half_fov_y, std::tan(std::numbers::pi / 6), kEps);
  EXPECT_NEAR(c.tan_half_fov_x, 2 * std::tan(std::numbers::pi / 6), kEps);  // W/H = 2
  // A tilted up vector only fixes the roll: the frame stays orthonormal.
  const CameraFrame t = make_camera({1, 2, 3}, {0, 0.5, 0}, {0.3, 1, 0.1}, 35, 64, 64);
  EXPECT_NEAR(glm::dot(t.forward, t.right), 0, kEps);
  EXPECT_NEAR(glm::dot(t.forward, t.up), 0, kEps);
  EXPECT_NEAR(glm::length(t.up), 1, kEps);
}

TEST(Camera, RaysAtTheImageCornersAndCentre) {
  const int w = 320, h = 240;
  const double fov_y = 50;
  const glm::dvec3 pos(-2.4, 1.7, 2.2), target(0, 0.45, 0), up(0, 1, 0);
  const CameraFrame c = make_camera(pos, target, up, fov_y, w, h);
  // The formula of docs/design.md §1, written out here.
  const glm::dvec3 f = glm::normalize(target - pos);
  const glm::dvec3 r = glm::normalize(glm::cross(f, up));
  const glm::dvec3 u = glm::cross(r, f);
  const double ty = std::tan(fov_y * std::numbers::pi / 360), tx = ty * w / h;
  auto expected = [&](double x, double y) {
    return glm::normalize(f + (2 * x / w - 1) * tx * r + (1 - 2 * y / h) * ty * u);
  };
  // (0, 0) is the top-left corner: left (-r) and up (+u).
  EXPECT_LT(dist(camera_ray(c, 0, 0), glm::normalize(f - tx * r + ty * u)), kEps);
  EXPECT_LT(dist(camera_ray(c, w, 0), glm::normalize(f + tx * r + ty * u)), kEps);
  EXPECT_LT(dist(camera_ray(c, 0, h), glm::normalize(f - tx * r - ty * u)), kEps);
  EXPECT_LT(dist(camera_ray(c, w, h), glm::normalize(f + tx * r - ty * u)), kEps);
  EXPECT_LT(dist(camera_ray(c, w / 2.0, h / 2.0), f), kEps);
  EXPECT_GT(glm::dot(camera_ray(c, 0, 0), u), 0);  // y downwards in pixels, up in the world
  EXPECT_LT(glm::dot(camera_ray(c, 0, 0), r), 0);
  // The full vertical field of view is the angle between the top and bottom edge centres.
  const double vertical = std::acos(glm::dot(camera_ray(c, w / 2.0, 0), camera_ray(c, w / 2.0, h)));
  EXPECT_NEAR(vertical * 180 / std::numbers::pi, fov_y, 1e-10);
  // Pixel (row i, column j) has its centre at (j + 0.5, i + 0.5).
  EXPECT_LT(dist(camera_ray(c, 0.5, 0.5), expected(0.5, 0.5)), kEps);
  EXPECT_LT(dist(camera_ray(c, w - 0.5, h - 0.5), expected(w - 0.5, h - 0.5)), kEps);
}

}  // namespace
}  // namespace trillium::conventions
