// The sample scenes of samples/scenes, with the real assets (samples/assets.sh, run here into
// <build>/samples-assets first; it fails, and so does every test, when libcgal-demo or
// blender-data is missing):
//   - the committed files name their assets as "../../assets/<kind>/<file>" and the copies
//     assets.sh installs differ only in that prefix ("../<kind>/<file>");
//   - each parses, imports with as many faces as its OFF files declare, stands on y = 0 at
//     1 m tall (samples/README.md), is framed by its camera, and renders a finite 16 x 16 frame
//     at 1 spp with the Monte Carlo reference;
//   - the environments' negative texels (DWAB compression) change their mean radiance by less
//     than 1e-3 when clamped, so the reference (raw maps) and `trillium light --clamp` (clamped)
//     integrate the same lighting to that tolerance (the policy of samples/README.md).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "format/conventions/camera.h"
#include "format/conventions/environment_mapping.h"
#include "format/image/image.h"
#include "format/scene/scene.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/lighting/environment_source.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/renderer.h"
#include "tests/samples/scenes/sample_assets.h"
#include "tests/support/files.h"
#include "tests/support/run_command.h"

namespace trillium::samples {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = TRILLIUM_SOURCE_DIR;
const fs::path kScenes = kSource / "samples" / "scenes";
const fs::path kAssets = kSampleAssets;
const std::string kPrefix = "../../assets/";
// As they appear in the JSON text: the opening quote, then the prefix.
const std::string kQuotedPrefix = "\"../../assets/", kQuotedCopyPrefix = "\"../";

using testing::slurp;

std::vector<std::string> scene_names() {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".json") v.push_back(e.path().stem().string());
  std::sort(v.begin(), v.end());
  return v;
}

// Every path-valued string of a scene file (meshes, environment map, textures).
std::vector<std::string> asset_paths(const nlohmann::json& j) {
  std::vector<std::string> v;
  for (const auto& m : j.at("meshes")) v.push_back(m.at("file"));
  if (j.at("environment").contains("file")) v.push_back(j["environment"]["file"]);
  const nlohmann::json materials = j.value("materials", nlohmann::json::object());
  for (const auto& [name, m] : materials.items())
    for (const char* k : {"albedo_texture", "base_color_texture", "metallic_roughness_texture",
                          "normal_texture", "diffuse_texture"})
      if (m.contains(k)) v.push_back(m[k]);
  return v;
}

// Faces an OFF file's header declares (OFF / line with vertex, face, edge counts).
size_t off_faces(const fs::path& f) {
  std::ifstream in(f);
  std::string magic;
  size_t v = 0, faces = 0;
  in >> magic >> v >> faces;
  return faces;
}

const auto* const kAssetsEnvironment = ::testing::AddGlobalTestEnvironment(new AssetsScript);

TEST(SampleScenes, TheDocumentedSetIsThere) {
  const std::vector<std::string> names = scene_names();
  for (const char* n : {"bunny-forest", "armadillo-courtyard", "dragon-sunset", "tiles-city"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(SampleScenes, AssetsScriptIsQuietWhenDone) {
  // assets_command() merges stderr itself.
  const testing::CommandResult r =
      testing::run_command(assets_command(), testing::Stderr::kInherit);
  ASSERT_TRUE(r.ran);
  const std::string& out = r.out;
  EXPECT_TRUE(r.status == 0) << out;
  EXPECT_EQ(out, "") << "a second run changed something";
}

class SampleScene : public ::testing::TestWithParam<std::string> {
 protected:
  fs::path committed() const { return kScenes / (GetParam() + ".json"); }
  fs::path installed() const { return kAssets / "scenes" / (GetParam() + ".json"); }
};

TEST_P(SampleScene, AssetPathsAndTheInstalledCopy) {
  const std::string text = slurp(committed());
  const nlohmann::json j = nlohmann::json::parse(text);
  for (const std::string& p : asset_paths(j)) {
    ASSERT_EQ(p.rfind(kPrefix, 0), 0u) << p << ": expected a path under " << kPrefix;
    EXPECT_TRUE(fs::exists(kAssets / p.substr(kPrefix.size())))
        << p << " is not among the assets samples/assets.sh installs";
  }
  // The copy: the same bytes with "../../assets/" replaced by "../".
  std::string want = text;
  for (size_t at = 0; (at = want.find(kQuotedPrefix, at)) != std::string::npos;
       at += kQuotedCopyPrefix.size())
    want.replace(at, kQuotedPrefix.size(), kQuotedCopyPrefix);
  EXPECT_EQ(slurp(installed()), want);
}

TEST_P(SampleScene, ImportsStandsOnTheGroundAndIsFramed) {
  const scene::Scene desc = scene::load_scene(installed());
  const pipeline::LoadedScene s = pipeline::import_scene(desc);
  ASSERT_TRUE(desc.ground.has_value());
  EXPECT_EQ(desc.ground->height, 0.0);
  ASSERT_EQ(s.meshes.size(), desc.meshes.size() + 1);
  const conventions::CameraFrame cam =
      conventions::make_camera(desc.camera.position, desc.camera.target, desc.camera.up,
                               desc.camera.fov_y_deg, desc.width, desc.height);
  for (size_t i = 0; i < desc.meshes.size(); ++i) {
    const pipeline::TriangleMesh& m = s.meshes[i];
    const auto& e = s.report.entries[i];
    EXPECT_EQ(e.faces_in, off_faces(desc.meshes[i].file)) << m.name;
    EXPECT_EQ(m.triangles.size(), e.faces_in - e.degenerate_faces - e.duplicate_faces) << m.name;
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (const glm::vec3& p : m.positions) {
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    // samples/README.md: each mesh stands on y = 0, 1 m tall, centred on x = z = 0.
    EXPECT_NEAR(lo.y, 0.0, 1e-6) << m.name;
    EXPECT_NEAR(hi.y, 1.0, 1e-6) << m.name;
    EXPECT_NEAR(lo.x + hi.x, 0.0, 1e-6) << m.name;
    EXPECT_NEAR(lo.z + hi.z, 0.0, 1e-6) << m.name;
    // Framed: every corner of the bounding box projects inside the image.
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 p{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
      const glm::dvec3 v = p - cam.position;
      const double z = glm::dot(v, cam.forward);
      ASSERT_GT(z, 0.0) << "a corner is behind the camera";
      const double sx = glm::dot(v, cam.right) / (z * cam.tan_half_fov_x);
      const double sy = glm::dot(v, cam.up) / (z * cam.tan_half_fov_y);
      EXPECT_LT(std::abs(sx), 0.95) << m.name << " corner " << c << " leaves the frame";
      EXPECT_LT(std::abs(sy), 0.95) << m.name << " corner " << c << " leaves the frame";
    }
  }
}

TEST_P(SampleScene, RendersATinyReferenceFrame) {
  const scene::Scene desc = scene::load_scene(installed());
  const pipeline::LoadedScene s = pipeline::import_scene(desc);
  const reference::Lighting lighting = reference::Lighting::load(desc.environment);
  reference::RenderOptions o;
  o.width = o.height = 16;
  o.spp = 1;
  o.threads = 2;
  const image::Image img = reference::render(s, lighting, o);
  ASSERT_EQ(img.width, 16);
  double covered = 0.0, sum = 0.0;
  for (int y = 0; y < 16; ++y) {
    for (int x = 0; x < 16; ++x) {
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(img.at(x, y, c))) << x << "," << y;
        sum += img.at(x, y, c);
      }
      covered += img.at(x, y, 3);
    }
  }
  EXPECT_GT(covered, 0.0);
  EXPECT_GT(sum, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Committed, SampleScene, ::testing::ValuesIn(scene_names()),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The environments the samples use: their negative texels (DWAB compression noise) are few
// and tiny, so clamping them (trillium light --clamp) moves the mean radiance by < 1e-3 relative.
TEST(SampleEnvironments, ClampingNegativesChangesAlmostNothing) {
  std::set<fs::path> maps;
  for (const std::string& n : scene_names()) {
    const scene::Scene d = scene::load_scene(kAssets / "scenes" / (n + ".json"));
    if (d.environment.file) maps.insert(*d.environment.file);
  }
  ASSERT_FALSE(maps.empty());
  for (const fs::path& f : maps) {
    const image::Image raw = image::read_image(f);
    image::Image clamped = raw;
    std::vector<std::string> warnings;
    pipeline::EnvironmentLoadOptions opt;
    opt.clamp = true;
    opt.warnings = &warnings;
    pipeline::validate_environment_map(clamped, f.string(), opt);
    double mean_raw = 0.0, mean_clamped = 0.0, lowest = 0.0;
    for (int row = 0; row < raw.height; ++row) {
      const double omega = conventions::equirect_texel_solid_angle(row, raw.width, raw.height);
      for (int col = 0; col < raw.width; ++col)
        for (int c = 0; c < 3; ++c) {
          mean_raw += omega * raw.at(col, row, c);
          mean_clamped += omega * clamped.at(col, row, c);
          lowest = std::min(lowest, double(raw.at(col, row, c)));
        }
    }
    EXPECT_GT(lowest, -0.01) << f;
    EXPECT_NEAR(mean_clamped / mean_raw, 1.0, 1e-3) << f;
    RecordProperty(f.stem().string() + "_lowest", std::to_string(lowest));
    RecordProperty(f.stem().string() + "_mean_change",
                   std::to_string(mean_clamped / mean_raw - 1.0));
  }
}

}  // namespace
}  // namespace trillium::samples
