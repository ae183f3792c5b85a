// The generated scenes rendered by the Monte Carlo reference (pipeline/reference, called as a
// library), at tiny sizes:
//   - the white furnace gives 1 at every pixel;
//   - the direction map proves docs/design.md §1 end to end: each background pixel shows
//     0.5 + 0.5 d for the camera ray d through it, with d computed here from the camera formula
//     of docs/design.md §1 (not from format/conventions), for views along every axis and with the
//     environment rotated; and a Lambert sphere of albedo 1 under it shows 0.5 + n / 3 (the
//     cosine-weighted mean of 0.5 + 0.5 d over the hemisphere of normal n), which checks that
//     light sampling looks the map up the same way the camera does.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "format/scene/scene.h"
#include "pipeline/generate/generators.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"
#include "tests/pipeline/generate/test_util.h"

namespace trillium::generate {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rendered {
  pipeline::LoadedScene scene;
  image::Image image;
};

pipeline::LoadedScene load(const std::filesystem::path& scene_json) {
  return pipeline::import_scene(scene::load_scene(scene_json));
}

image::Image render(const pipeline::LoadedScene& s, int spp, uint64_t seed = 1) {
  const reference::Lighting lighting = reference::Lighting::load(s.desc.environment);
  reference::RenderOptions o;
  o.spp = spp;
  o.seed = seed;
  o.threads = 2;
  return reference::render(s, lighting, o);
}

// docs/design.md §1, written out: the ray through continuous image point (x, y).
glm::dvec3 design_ray(const scene::Camera& c, int w, int h, double x, double y) {
  const glm::dvec3 f = glm::normalize(c.target - c.position);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 u = glm::cross(r, f);
  const double ty = std::tan(c.fov_y_deg * kPi / 360.0), tx = ty * double(w) / double(h);
  return glm::normalize(f + (2.0 * x / w - 1.0) * tx * r + (1.0 - 2.0 * y / h) * ty * u);
}

// R_y(phi) d by the right-hand rule (docs/design.md §1: the map is looked up at R_y(phi) d).
glm::dvec3 rotate_y(const glm::dvec3& d, double phi_deg) {
  const double a = phi_deg * kPi / 180.0;
  return {std::cos(a) * d.x + std::sin(a) * d.z, d.y, -std::sin(a) * d.x + std::cos(a) * d.z};
}

TEST(Furnace, EveryPixelIsOne) {
  testing::TempDir dir;
  GenerateOptions o;
  o.size = glm::ivec2(32, 32);
  generate("furnace", dir.path(), o);
  const pipeline::LoadedScene s = load(dir / "scene.json");
  const image::Image img = render(s, 4);
  ASSERT_EQ(img.channels, 4);
  int covered = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      // Lambert albedo 1 under radiance 1, shading normal = face normal: cosine-sampled
      // estimates are exactly 1 per sample, so only float rounding remains.
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(x, y, c), 1.0, 1e-5) << x << "," << y;
      if (img.at(x, y, 3) == 1.0f) ++covered;
    }
  }
  // The sphere (radius 0.5 at distance 3, 30 deg field of view) covers a disk of radius
  // tan(asin(0.5 / 3)) / tan(15 deg) * 16 = 10.1 pixels: about 320 pixels, fully covered ~260.
  EXPECT_GT(covered, 230);
  EXPECT_LT(covered, 330);
}

class DirectionMap : public ::testing::Test {
 protected:
  static constexpr int kWidth = 32, kHeight = 16, kEnvHeight = 128;

  void SetUp() override {
    GenerateOptions o;
    o.size = glm::ivec2(kWidth, kHeight);
    o.env_size = glm::ivec2(2 * kEnvHeight, kEnvHeight);
    generate("direction-map", dir_.path(), o);
    scene_ = load(dir_ / "scene.json");
  }

  // Renders the scene seen from `position` towards `target` and checks every background pixel
  // against 0.5 + 0.5 R_y(rotation) d. Returns the number of background pixels checked.
  int check_background(const glm::dvec3& position, const glm::dvec3& target, const glm::dvec3& up,
                       double rotation_deg) {
    pipeline::LoadedScene s = scene_;
    s.desc.camera.position = position;
    s.desc.camera.target = target;
    s.desc.camera.up = up;
    s.desc.environment.rotation_deg = rotation_deg;
    const image::Image img = render(s, 16);
    // Nearest texels: a texel's value is that of its centre, at most half a texel diagonal
    // (pi / H * sqrt(2) / 2, since texels are at most pi / H wide on the sphere) from any
    // direction inside it, and 0.5 + 0.5 d changes by at most half the angle. The pixel
    // average adds a second-order term (< 1e-3 at these pixel sizes).
    const double tol = 0.5 * (kPi / kEnvHeight) * std::sqrt(0.5) + 1e-3;
    int checked = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        if (img.at(x, y, 3) != 0.0f) continue;  // some sample hit a sphere
        const glm::dvec3 d = design_ray(s.desc.camera, img.width, img.height, x + 0.5, y + 0.5);
        const glm::dvec3 want = 0.5 + 0.5 * rotate_y(d, rotation_deg);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(img.at(x, y, c), want[c], tol)
              << "pixel (" << x << ", " << y << "), channel " << c << ", ray (" << d.x << ", "
              << d.y << ", " << d.z << "), rotation " << rotation_deg;
        ++checked;
      }
    }
    return checked;
  }

  testing::TempDir dir_;
  pipeline::LoadedScene scene_;
};

TEST_F(DirectionMap, BackgroundShowsTheRayDirection) {
  const glm::dvec3 o(0.0), y(0, 1, 0);
  // The scene's own view (+X at the centre, +Z to the right, +Y up), then every other axis.
  EXPECT_GT(check_background(o, {1, 0, 0}, y, 0.0), kWidth * kHeight / 2);
  // (The spheres may enter the side views; their pixels are skipped.)
  EXPECT_GT(check_background(o, {0, 0, 1}, y, 0.0), kWidth * kHeight / 2);
  EXPECT_EQ(check_background(o, {-1, 0, 0}, y, 0.0), kWidth * kHeight);
  EXPECT_GT(check_background(o, {0, 0, -1}, y, 0.0), kWidth * kHeight / 2);
  EXPECT_EQ(check_background(o, {0, 1, 0}, {1, 0, 0}, 0.0), kWidth * kHeight);
  EXPECT_GT(check_background(o, {0, -1, 0}, {1, 0, 0}, 0.0), kWidth * kHeight / 2);
}

TEST_F(DirectionMap, RotationTurnsTheLookupAboutY) {
  const glm::dvec3 o(0.0), y(0, 1, 0);
  // rotation 90: the view towards +X sees what the unrotated map shows towards -Z.
  EXPECT_GT(check_background(o, {1, 0, 0}, y, 90.0), kWidth * kHeight / 2);
  EXPECT_GT(check_background(o, {0, 0, 1}, y, -30.0), kWidth * kHeight / 2);
  EXPECT_EQ(check_background(o, {0, 1, 0}, {1, 0, 0}, 135.0), kWidth * kHeight);
  EXPECT_EQ(check_background(o, {-1, 0, 0}, y, -90.0), kWidth * kHeight);
}

TEST_F(DirectionMap, LambertSphereShowsTheCosineMean) {
  // The Lambert sphere alone (the mirror sphere would hide part of its sky), seen close up.
  pipeline::LoadedScene s = scene_;
  s.meshes.erase(s.meshes.begin());
  const glm::dvec3 centre{4.0, -1.3, 1.6};
  const double radius = 0.8;
  s.desc.camera.position = centre + glm::dvec3(-2.0, 0.5, -1.0);
  s.desc.camera.target = centre;
  s.desc.camera.up = {0, 1, 0};
  s.desc.camera.fov_y_deg = 45.0;
  s.desc.width = s.desc.height = 24;
  const image::Image img = render(s, 1024, 7);
  int checked = 0;
  double worst = 0.0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y, 3) != 1.0f) continue;
      // The analytic sphere's normal where the pixel-centre ray meets it.
      const glm::dvec3 d = design_ray(s.desc.camera, 24, 24, x + 0.5, y + 0.5);
      const glm::dvec3 oc = s.desc.camera.position - centre;
      const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - radius * radius;
      const double disc = b * b - c;
      if (disc <= 0.0) continue;
      const glm::dvec3 n = glm::normalize(oc + (-b - std::sqrt(disc)) * d);
      if (glm::dot(n, -d) < 0.5) continue;  // near the silhouette the pixel's normals spread
      const glm::dvec3 want = 0.5 + n / 3.0;
      for (int ch = 0; ch < 3; ++ch) {
        // 1024 samples of a [0, 1] radiance: standard error about 0.01; the texel and facet
        // approximations are far smaller. A wrong axis or sign moves a channel by up to 2/3.
        EXPECT_NEAR(img.at(x, y, ch), want[ch], 0.06) << "pixel (" << x << ", " << y << ")";
        worst = std::max(worst, std::abs(img.at(x, y, ch) - want[ch]));
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 150);
  RecordProperty("worst_error", std::to_string(worst));
}

}  // namespace
}  // namespace trillium::generate
