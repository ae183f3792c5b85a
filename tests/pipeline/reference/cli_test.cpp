// `trillium reference`, run as a program: flags and their defaults, errors, the JSON report,
// the EXR + PNG pair with their metadata, and byte-identical output for 1 and 2 threads.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/pipeline/reference/test_scenes.h"
#include "tests/support/files.h"
#include "tests/support/run_command.h"

namespace trillium::testing {
namespace {

namespace fs = std::filesystem;

const std::string kTool = std::string(TRILLIUM_BINARY_DIR) + "/bin/trillium";

using ToolRun = testing::CommandResult;  // stdout

ToolRun run(const std::string& args) {
  return testing::run_command(kTool + " " + args, false);
}

class ReferenceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trillium_reference_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    const pipeline::TriangleMesh s = make_sphere({0, 0.5, 0}, 0.5, 2, true);
    std::ofstream obj(dir_ / "sphere.obj");
    for (const auto& p : s.positions) obj << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    for (const auto& n : s.normals) obj << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
    for (const auto& t : s.triangles)
      obj << "f " << t[0] + 1 << "//" << t[0] + 1 << ' ' << t[1] + 1 << "//" << t[1] + 1 << ' '
          << t[2] + 1 << "//" << t[2] + 1 << '\n';
    std::ofstream(dir_ / "scene.json") << R"({
      "meshes": [{"file": "sphere.obj", "material": "clay"}],
      "materials": {"clay": {"type": "lambert", "albedo": [0.8, 0.7, 0.6]},
                    "floor": {"type": "metallic-roughness", "base_color": [0.5, 0.5, 0.5],
                              "metallic": 0.0, "roughness": 0.6}},
      "ground": {"height": 0.0, "half_size": 10.0, "material": "floor"},
      "camera": {"position": [0, 1.2, 3], "target": [0, 0.4, 0], "up": [0, 1, 0], "fov_y_deg": 40},
      "image": {"width": 32, "height": 24},
      "environment": {"constant": [0.3, 0.4, 0.5],
                      "sun": {"direction": [1, 2, 1], "angular_radius_deg": 1.0, "irradiance": [2, 2, 2]}}
    })";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TEST_F(ReferenceCli, HelpListsEveryFlagWithItsDefault) {
  const ToolRun r = run("reference --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s :
       {"-o,--output", "--spp INT:POSITIVE=64", "--seed UINT=0", "--threads INT:NONNEGATIVE=0",
        "--size", "--tonemap", "=pbr-neutral", "--exposure FLOAT=0", "--json", "-q,--quiet",
        "--progress", "--target-psnr", "--time", "--max-spp INT:INT in [2 - 16777216]=65536",
        "--sampler", "=sobol", "--map-sampling", "=compensated"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing from:\n" << r.out;
}

TEST_F(ReferenceCli, RejectsBadArguments) {
  const std::string scene = path("scene.json");
  EXPECT_NE(run("reference " + scene + " -o " + path("a.exr") + " --no-such-flag").status, 0);
  EXPECT_EQ(run("reference " + scene + " -o " + path("a.png")).status, 1);
  EXPECT_EQ(run("reference " + scene + " -o " + path("a.exr") + " --size 20by12").status, 1);
  EXPECT_NE(run("reference " + scene + " -o " + path("a.exr") + " --tonemap filmic").status, 0);
  EXPECT_NE(run("reference " + path("missing.json") + " -o " + path("a.exr")).status, 0);
  EXPECT_NE(run("reference " + scene + " -o " + path("a.exr") + " --target-psnr -3").status, 0);
  EXPECT_NE(run("reference " + scene + " -o " + path("a.exr") + " --sampler halton").status, 0);
  EXPECT_FALSE(fs::exists(path("a.exr")));
  EXPECT_FALSE(fs::exists(path("a.png")));
}

TEST_F(ReferenceCli, WritesExrPngAndJsonReport) {
  const ToolRun r =
      run("reference " + path("scene.json") + " -o " + path("ref.exr") +
          " --size 20x12 --spp 4 --seed 3 --threads 1 --tonemap aces --exposure -1 --json");
  ASSERT_EQ(r.status, 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 20);
  EXPECT_EQ(j["height"], 12);
  EXPECT_EQ(j["spp"], 4);
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["camera_samples"], 20 * 12 * 4);
  EXPECT_GT(j["samples_per_second"].get<double>(), 0.0);
  EXPECT_GE(j["render_seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["tonemap"], "aces");
  const image::Image exr = image::read_image(path("ref.exr"), false);
  EXPECT_EQ(exr.width, 20);
  EXPECT_EQ(exr.height, 12);
  EXPECT_EQ(exr.channels, 4);
  const image::Metadata em = image::read_image_metadata(path("ref.exr"));
  EXPECT_EQ(em.at("spp"), "4");
  EXPECT_EQ(em.at("seed"), "3");
  EXPECT_EQ(em.at("tonemap"), "aces");
  const image::Metadata pm = image::read_image_metadata(path("ref.png"));
  EXPECT_EQ(pm.at("tonemap"), "aces");
  EXPECT_EQ(image::read_image(path("ref.png")).width, 20);
  // Coverage: the bottom row sees the ground, the top row the sky above the horizon.
  for (int x = 0; x < exr.width; ++x) {
    EXPECT_EQ(exr.at(x, exr.height - 1, 3), 1.0f);
    EXPECT_EQ(exr.at(x, 0, 3), 0.0f);
    // A miss sees the lighting: the constant sky (the sun is not in view).
    EXPECT_FLOAT_EQ(exr.at(x, 0, 2), 0.5f);
  }
}

// --target-psnr renders until the noise estimate meets it, reports it in the JSON and in the
// EXR's metadata, and counts both halves in spp.
TEST_F(ReferenceCli, TargetPsnrReportsTheNoiseEstimate) {
  const ToolRun r = run("reference " + path("scene.json") + " -o " + path("n.exr") +
                        " --size 20x12 --target-psnr 30 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("noise_estimate")) << r.out;
  EXPECT_GE(j["noise_estimate"]["psnr_db"].get<double>(), 30.0);
  EXPECT_GT(j["noise_estimate"]["rmse"].get<double>(), 0.0);
  EXPECT_GT(j["noise_estimate"]["peak"].get<double>(), 0.0);
  EXPECT_EQ(j["target_reached"], true);
  EXPECT_EQ(j["target_psnr_db"], 30.0);
  EXPECT_EQ(j["spp"].get<int>() % 2, 0);
  EXPECT_EQ(j["sampler"], "sobol");
  const image::Metadata em = image::read_image_metadata(path("n.exr"));
  EXPECT_GE(std::stod(em.at("noise_psnr_db")), 30.0);
  EXPECT_EQ(em.at("spp"), std::to_string(j["spp"].get<int>()));
  // With a cap below what the target needs it stops there and says so.
  const ToolRun capped = run("reference " + path("scene.json") + " -o " + path("c.exr") +
                             " --size 20x12 --target-psnr 80 --max-spp 8 --json");
  ASSERT_EQ(capped.status, 0) << capped.out;
  const nlohmann::json c = nlohmann::json::parse(capped.out);
  EXPECT_EQ(c["target_reached"], false);
  EXPECT_EQ(c["spp"], 8);
}

// --no-ground leaves the floor out, so A is the sphere's coverage alone; --noise-mask estimates
// the noise over the mask's pixels, which is what decides when a --target-psnr render stops.
TEST_F(ReferenceCli, NoGroundAndNoiseMask) {
  const ToolRun bare = run("reference " + path("scene.json") + " -o " + path("s.exr") +
                           " --size 20x12 --spp 4 --no-ground -q");
  ASSERT_EQ(bare.status, 0) << bare.out;
  const image::Image s = image::read_image(path("s.exr"));
  size_t sphere = 0, all = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      sphere += s.at(x, y, 3) >= 1.0f;
      all += s.at(x, y, 3) > 0.0f;
    }
  EXPECT_GT(sphere, 10u);
  EXPECT_LT(all, 20u * 12u);  // the floor covered every pixel; the sphere alone does not
  // The sphere's pixels as a mask, and a mask that keeps no pixel.
  image::Image mask(20, 12, 1), none(20, 12, 1);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) mask.at(x, y, 0) = s.at(x, y, 3) >= 1.0f ? 1.0f : 0.0f;
  image::write_exr(dir_ / "mask.exr", mask);
  image::write_exr(dir_ / "none.exr", none);
  const std::string noisy = " --size 20x12 --target-psnr 30 --json --noise-mask ";
  const ToolRun masked =
      run("reference " + path("scene.json") + " -o " + path("m.exr") + noisy + path("mask.exr"));
  ASSERT_EQ(masked.status, 0) << masked.out;
  const nlohmann::json j = nlohmann::json::parse(masked.out);
  EXPECT_GE(j["noise_estimate"]["psnr_db"].get<double>(), 30.0);
  EXPECT_EQ(j["noise_estimate"]["values"].get<size_t>(), 3u * sphere);
  // Bad masks name the file: no pixel kept, the wrong size, or no noise target to use it for.
  const auto run_with_errors = [](const std::string& args) {
    return testing::run_command(kTool + " " + args, true);
  };
  const ToolRun empty = run_with_errors("reference " + path("scene.json") + " -o " + path("e.exr") +
                                        noisy + path("none.exr"));
  EXPECT_EQ(empty.status, 1);
  EXPECT_NE(empty.out.find("none.exr: keeps no pixel"), std::string::npos) << empty.out;
  const ToolRun sized =
      run_with_errors("reference " + path("scene.json") + " -o " + path("e.exr") +
                      " --size 16x12 --target-psnr 30 --noise-mask " + path("mask.exr"));
  EXPECT_EQ(sized.status, 1);
  EXPECT_NE(sized.out.find("20x12, the render is 16x12"), std::string::npos) << sized.out;
  const ToolRun fixed = run_with_errors("reference " + path("scene.json") + " -o " + path("e.exr") +
                                        " --size 20x12 --noise-mask " + path("mask.exr"));
  EXPECT_EQ(fixed.status, 1);
  EXPECT_FALSE(fs::exists(dir_ / "e.exr"));
}

TEST_F(ReferenceCli, ByteIdenticalForOneAndTwoThreads) {
  const std::string common = " --spp 8 --seed 11 -q";
  ASSERT_EQ(
      run("reference " + path("scene.json") + " -o " + path("t1.exr") + " --threads 1" + common)
          .status,
      0);
  ASSERT_EQ(
      run("reference " + path("scene.json") + " -o " + path("t2.exr") + " --threads 2" + common)
          .status,
      0);
  const std::string a = slurp(path("t1.exr")), b = slurp(path("t2.exr"));
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "EXR files differ between 1 and 2 threads";
  EXPECT_TRUE(slurp(path("t1.png")) == slurp(path("t2.png")));
}

}  // namespace
}  // namespace trillium::testing
