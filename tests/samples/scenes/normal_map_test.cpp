// A normal-mapped metal floor reflecting the bunny, against `trillium reference` (issue 16: a
// normal-mapped glossy surface under the sunset map). The floor (base colour 0.9, metallic 1,
// roughness 0.3) carries 4 x 4 sin.sin bumps per 1 m tile that tilt its normal by up to 9
// degrees; the golden's Lambert bunny stands on it; blender-data's sunset.exr lights it. One bake
// at the all-frequency preset (atlas 64 texels a side, to keep the test short), the CPU
// evaluator in the lookup mode at 128², SSAA 2 (and the GL renderer, which must agree with it),
// scored against a 256-spp reference (seed 0) on
// the ground off the bunny, 2 px in from its edges, and on three bands of it: far (the top
// quarter of the image), middle, and front (the bottom 30 %, where the bunny's reflection lies).
// The noise is the seed-1 reference against seed 0, with the same peak.
//
// A normal map turns the sample's frame; V was traced in the interpolated normal's. The
// occlusion form's triple product meets V in V's own frame and U counts no light from below V's
// plane (triple_kernel.cpp, glossy.h). Where the footprint spans many texels of the map, U is the
// mean over the frames the map turns along it, those turned away from the camera adding nothing
// (surface_kernel.h footprint_frames). The floor's GGX lobes get the preset's finer view grid
// (56 views at roughness 0.3, BakeSettings::views_for). Measured (docs/glossy.md):
// (columns: V turned with the lobe, V in its own frame, and the footprint's frames, and 56 views
// (32 before), and U from the horizon's mirror)
//            noise      turned      own frame   footprint   56 views   mirror
//   ground   43.25 dB   31.78 dB    38.96 dB    40.05 dB    40.73 dB   41.17 dB
//   far      40.65 dB   34.10 dB    37.22 dB    41.51 dB    41.51 dB   42.32 dB
//   middle   44.25 dB   40.41 dB    44.39 dB    44.95 dB    44.97 dB   46.01 dB
//   front    44.35 dB   28.18 dB    37.04 dB    37.04 dB    38.02 dB   38.24 dB
// every band's mean ratio now within 0.4 % (the floor's U reads the remainder mirrored below the
// horizon, docs/glossy.md). The thresholds sit a little under the figures now. The
// issue's target, 3 dB from the noise, is met and enforced on the ground as a whole and on the far
// and middle bands. In front of the bunny, where its reflection lies, the floor is still 6.1 dB
// from the noise (issue 16 stays open; docs/glossy.md says what is left).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/samples/scenes/reference_renders.h"
#include "tests/samples/scenes/sample_assets.h"
#include "tests/support/image_score.h"
#include "tests/support/tools.h"

namespace trillium::samples {
namespace {

namespace fs = std::filesystem;

const auto* const kAssetsEnvironment = ::testing::AddGlobalTestEnvironment(new AssetsScript);

using testing::run_ok;
using testing::tool;

constexpr double kPi = 3.14159265358979323846;

// A 256² tangent-space normal map of the height field h = a sin(8 pi u) sin(8 pi v) over one
// tile, a chosen so that the steepest slope is tan(9 degrees).
void write_bumps(const fs::path& file) {
  const int n = 256;
  const double slope = std::tan(9.0 * kPi / 180.0);
  image::Image img(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (y + 0.5) / n, w = 8.0 * kPi;
      const double hu = slope * std::cos(w * u) * std::sin(w * v);
      const double hv = slope * std::sin(w * u) * std::cos(w * v);
      const double len = std::sqrt(hu * hu + hv * hv + 1.0);
      const double nrm[3] = {-hu / len, -hv / len, 1.0 / len};
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = float(0.5 * (nrm[c] + 1.0));
    }
  image::write_png(file, img);
}

// The scene: the bunny-forest golden's mesh and camera on the bumped metal floor, at 128².
fs::path write_scene(const fs::path& dir) {
  const fs::path bumps = dir / "bumps.png";
  write_bumps(bumps);
  const nlohmann::json j = {
      {"meshes",
       {{{"file", (fs::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden/bunny-forest/mesh.ply")},
         {"material", "bunny"}}}},
      {"materials",
       {{"bunny", {{"type", "lambert"}, {"albedo", {0.6, 0.5, 0.4}}}},
        {"floor",
         {{"type", "metallic-roughness"},
          {"base_color", {0.9, 0.9, 0.9}},
          {"metallic", 1.0},
          {"roughness", 0.3},
          {"normal_texture", bumps.string()}}}}},
      {"ground", {{"height", 0.0}, {"half_size", 10.0}, {"material", "floor"}, {"uv_scale", 1.0}}},
      {"camera",
       {{"position", {-2.4, 1.7, 2.2}},
        {"target", {0.0, 0.45, 0.0}},
        {"up", {0, 1, 0}},
        {"fov_y_deg", 32.0}}},
      {"image", {{"width", 128}, {"height", 128}}},
      {"environment",
       {{"file", (kSampleAssets / "environments" / "sunset.exr").string()},
        {"rotation_deg", 0.0},
        {"intensity", 1.0}}}};
  const fs::path out = dir / "normal-mapped.json";
  std::ofstream(out) << j.dump(2);
  return out;
}

struct Band {
  const char* name;
  double top, bottom;  // rows, as fractions of the image height
  double threshold;    // dB, a little under the measured figure
  bool within_noise;   // the target holds: within 3 dB of the reference's noise
};

TEST(NormalMappedFloor, ReflectsTheBunnyWhereTheGeometryPutsIt) {
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("trillium-normal-map-{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path scene = write_scene(dir);
  const fs::path object = dir / "object.glb", light = dir / "light.glb", out = dir / "lookup.exr",
                 out_gl = dir / "lookup-gl.exr";
  ASSERT_NO_FATAL_FAILURE(
      run_ok(fmt::format("{} bake {} --preset all-frequency --atlas-res 64 -o {} -q",
                         tool("trillium"), scene.string(), object.string())));
  ASSERT_NO_FATAL_FAILURE(run_ok(
      fmt::format("{} light {} --strategy lookup -o {} -q", tool("trillium"),
                  (kSampleAssets / "environments" / "sunset.exr").string(), light.string())));
  for (const auto& [device, file] : {std::pair{"--cpu", out}, std::pair{"", out_gl}}) {
    ASSERT_NO_FATAL_FAILURE(run_ok(fmt::format(
        "{} {} --light {} --scene {} --headless {} --ssaa 2 --mode wavelet-lookup --out {} "
        "--no-stream -q",
        tool("trillium-player"), object.string(), light.string(), scene.string(), device,
        file.string())));
  }
  const References refs = render_references(scene, dir, "");
  ASSERT_FALSE(HasFatalFailure());
  const image::Image &ref0 = refs.seed0, &ref1 = refs.seed1, &bunny = refs.mesh;
  const image::Image img = image::read_image(out, false);

  ASSERT_EQ(ref0.channels, 4);
  ASSERT_EQ(bunny.channels, 4);
  ASSERT_EQ(img.width, ref0.width);
  ASSERT_EQ(img.height, ref0.height);
  const Mask ground = ground_mask(ref0, bunny);
  // The GL renderer's shaders mirror the CPU's (README: relative MSE <= 1e-6), on the ground's
  // pixels: at the floor's far edge the two rasterisers may cover a sample differently.
  const image::Image gl = image::read_image(out_gl, false);
  ASSERT_EQ(gl.data.size(), img.data.size());
  double diff = 0, norm = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) {
        if (!ground.at(x, y)) continue;
        const double g = gl.at(x, y, c), v = img.at(x, y, c);
        diff += (g - v) * (g - v);
        norm += v * v;
      }
  std::printf("[normal-map] GL against CPU on the ground: relative MSE %.3g\n", diff / norm);
  EXPECT_LE(diff / norm, 1e-6);
  for (const Band& b :
       {Band{"ground", 0.0, 1.0, 40.9, true}, Band{"far", 0.0, 0.25, 42.0, true},
        Band{"middle", 0.25, 0.7, 45.7, true}, Band{"front", 0.7, 1.0, 38.0, false}}) {
    const int top = int(b.top * ref0.height), bottom = int(b.bottom * ref0.height);
    const auto in = [&](int x, int y) { return y >= top && y < bottom && ground.at(x, y); };
    const double peak = testing::peak_over(ref0, in);
    const testing::ImageScore noise = testing::score_image(ref0, ref1, peak, in),
                              s = testing::score_image(ref0, img, peak, in);
    std::printf("[normal-map] %s: %.2f dB against %.2f dB of noise, mean ratio %.4f %.4f %.4f\n",
                b.name, s.psnr, noise.psnr, s.channel_ratio[0], s.channel_ratio[1],
                s.channel_ratio[2]);
    EXPECT_GE(s.psnr, b.threshold) << b.name;
    if (b.within_noise) {
      EXPECT_GE(s.psnr, noise.psnr - 3.0) << b.name;
    }
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(s.channel_ratio[c], 1.0, 0.02) << b.name << " channel " << c;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trillium::samples
