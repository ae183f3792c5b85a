// trillium-player end to end on generated archive files (trillium-write-test-archives):
//   headless   --out .exr is linear RGBA with A = coverage and equals the CPU evaluator's image of
//              the same files (1e-3 relative per pixel, the parity metric's floor), .png is the
//              tone-mapped preview, --json reports per-frame GPU times (adding up to no more
//              than the frames' wall time), memory per part, upload and first-frame times for
//              every mode; --scene supplies camera, size, rotation and
//              intensity, flags override it; bad input exits non-zero naming the problem
//   window     under Xvfb: opens, renders, takes a screenshot (PNG) that is not empty. Skipped
//              only when no X server can start (xvfb-run missing or failing), and then a failure
//              when the CI environment variable is set.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/container/archive_io.h"
#include "format/image/image.h"
#include "format/validate/validator.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/scene/resident_scene.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/validate/corpus.h"
#include "tests/support/run_command.h"

namespace trillium {
namespace {

namespace fs = std::filesystem;

using testing::CommandResult;
CommandResult run(const std::string& cmd) {
  return testing::run_command(cmd, true);
}
CommandResult run_stdout(const std::string& cmd) {
  return testing::run_command(cmd, false);
}

const fs::path& data_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::path(::testing::TempDir()) / ("trillium-player-test-" + std::to_string(getpid()));
    const CommandResult r = run(std::string(TRILLIUM_WRITE_ARCHIVES) + " " + d.string());
    if (r.status != 0) throw std::runtime_error("writing the test archives failed: " + r.out);
    return d;
  }();
  return dir;
}

std::string player() {
  return std::string(TRILLIUM_PLAYER);
}
std::string obj() {
  return (data_dir() / "object.glb").string();
}
std::string light() {
  return (data_dir() / "light.glb").string();
}
std::string light_euler() {
  return (data_dir() / "light-euler.glb").string();
}
const char* kCamera = "1.5,1.15,2.1,0,0.35,0,50";

TEST(PlayerHeadless, ExrIsLinearCoverageAndMatchesTheCpuEvaluator) {
  const fs::path exr = data_dir() / "lookup.exr";
  const CommandResult r = run(
      player() + " " + obj() + " --light " + light() + " --light " + light_euler() +
      " --headless -q --size 64x48 --camera " + kCamera +
      " --env-rotation 20 --intensity 1.5 --mode wavelet-lookup --frames 2 --out " + exr.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const image::Image img = image::read_image(exr);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 48);
  ASSERT_EQ(img.channels, 4);
  // The same files through the CPU evaluator.
  runtime::ResidentScene scene = runtime::load_resident_scene(obj(), {light(), light_euler()});
  cpu::CpuEvaluator ev(scene);
  runtime::ShadingOptions o;
  o.mode = runtime::ShadingMode::kWaveletLookup;
  o.env_rotation_deg = 20;
  o.intensity = 1.5;
  runtime::ImageSpec spec;
  spec.width = 64;
  spec.height = 48;
  spec.camera.position = {1.5, 1.15, 2.1};
  spec.camera.target = {0, 0.35, 0};
  spec.camera.fov_y_deg = 50;
  const image::Image ref = ev.render(o, spec);
  int covered = 0, background = 0, far = 0;
  double mean = 0;
  for (size_t i = 0; i < ref.pixel_count(); ++i)
    mean += std::fabs(ref.data[4 * i]) / double(ref.pixel_count());
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      const float a = img.at(x, y, 3);
      EXPECT_TRUE(a == 0.0f || a == 1.0f);
      (a == 1.0f ? covered : background)++;
      if (a != ref.at(x, y, 3)) continue;  // the rasterizers disagree at an edge
      for (int c = 0; c < 3; ++c) {
        const double d = std::fabs(img.at(x, y, c) - ref.at(x, y, c));
        if (d > 1e-3 * std::max<double>(std::fabs(ref.at(x, y, c)), 0.01 * mean)) ++far;
      }
    }
  }
  EXPECT_GT(covered, 500);
  EXPECT_GT(background, 100);
  EXPECT_EQ(far, 0);
}

TEST(PlayerHeadless, EveryModeReportsTimesMemoryAndUploads) {
  for (const std::string mode : {"paper", "wavelet-lookup", "wavelet-table"}) {
    const fs::path png = data_dir() / (mode + ".png");
    const CommandResult r = run_stdout(player() + " " + obj() + " --light " + light() +
                                       " --headless --json --size 48x36 --mode " + mode +
                                       " --frames 3 --ssaa 2 --out " + png.string());
    ASSERT_EQ(r.status, 0) << mode;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mode"], mode);
    EXPECT_EQ(j["width"], 48);
    EXPECT_EQ(j["ssaa"], 2);
    EXPECT_EQ(j["frames"].size(), 3u);
    // The GPU clock agrees with the wall clock: the frames ran inside frames_wall_ms, so their
    // GPU times add up to no more (llvmpipe once answered the first query with the time since
    // boot, 3.9e6 ms for a 900 ms frame).
    double gpu_sum = 0.0;
    for (const auto& f : j["frames"]) {
      EXPECT_GT(f["total_ms"].get<double>(), 0.0);
      EXPECT_GE(f["shade_ms"].get<double>(), 0.0);
      gpu_sum += f["total_ms"].get<double>();
    }
    EXPECT_LE(gpu_sum, j["frames_wall_ms"].get<double>() + 1.0) << mode;
    EXPECT_GT(j["fps"].get<double>(), 0.0);
    EXPECT_GT(j["first_frame_ms"].get<double>(), 0.0);
    EXPECT_GE(j["upload_ms"].get<double>(), 0.0);
    EXPECT_GE(j["first_frame_bands"].get<int>(), 1);
    bool has_band0 = false, has_total = false;
    for (const auto& p : j["memory"]) {
      if (p["part"] == "visibility/band0") has_band0 = p["gpu_bytes"].get<uint64_t>() > 0;
      if (p["part"] == "total")
        has_total = p["gpu_bytes"].get<uint64_t>() > 0 && p["cpu_bytes"].get<uint64_t>() > 0;
    }
    EXPECT_TRUE(has_band0);
    EXPECT_TRUE(has_total);
    const image::Image prev = image::read_image(png, false);
    EXPECT_EQ(prev.width, 48);
    EXPECT_EQ(image::read_image_metadata(png).at("tonemap"), "pbr-neutral");
  }
}

TEST(PlayerHeadless, SceneFileGivesCameraSizeAndEnvironmentFlagsOverride) {
  const std::string scene = (data_dir() / "scene.json").string();
  const CommandResult a = run_stdout(player() + " " + obj() + " --light " + light() + " --scene " +
                                     scene + " --headless --json");
  ASSERT_EQ(a.status, 0) << run(player() + " " + obj() + " --light " + light() + " --scene " +
                                scene + " --headless")
                                .out;
  const nlohmann::json ja = nlohmann::json::parse(a.out);
  EXPECT_EQ(ja["width"], 80);
  EXPECT_EQ(ja["height"], 60);
  EXPECT_NE(ja["settings"].get<std::string>().find("rotation 35 deg, intensity 1.25"),
            std::string::npos)
      << ja["settings"];
  const CommandResult b =
      run_stdout(player() + " " + obj() + " --light " + light() + " --scene " + scene +
                 " --headless --json --size 40x30 --env-rotation -10 --intensity 2");
  ASSERT_EQ(b.status, 0);
  const nlohmann::json jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["width"], 40);
  EXPECT_NE(jb["settings"].get<std::string>().find("rotation -10 deg, intensity 2"),
            std::string::npos);
}

TEST(PlayerHeadless, BadInputExitsNonZeroNamingTheProblem) {
  const std::string base = player() + " " + obj() + " --light " + light() + " --headless -q ";
  CommandResult r = run(base + "--no-such-flag");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("no-such-flag"), std::string::npos) << r.out;
  r = run(player() + " " + obj() + " --light " + light_euler() +
          " --headless --mode wavelet-lookup");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("prefiltered environment"), std::string::npos) << r.out;
  r = run(base + "--camera 1,2,3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--camera"), std::string::npos) << r.out;
  r = run(base + "--mode fast");
  EXPECT_NE(r.out.find("unknown mode 'fast'"), std::string::npos) << r.out;
  r = run(player() + " /nonexistent/object.glb --light " + light() + " --headless");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("/nonexistent/object.glb"), std::string::npos) << r.out;
  r = run(base + "--out image.bmp");
  EXPECT_NE(r.out.find(".png or .exr"), std::string::npos) << r.out;
}

// Hostile archives on the player's load path: a malformed id and a resource budget are refused
// with the validator's codes (exit 1), before anything is rendered.
TEST(PlayerHeadless, HostileArchivesAndBudgetsExitOneWithTheirCode) {
  std::ifstream in(obj(), std::ios::binary);
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  nlohmann::json j = trillium::testing::glb_json(bytes);
  j["meshes"][0]["primitives"][0]["extensions"]["TRILLIUM_prt_relighting"]["visibility"] = 1e19;
  const fs::path hostile = data_dir() / "visibility-1e19.glb";
  {
    const std::vector<uint8_t> out = trillium::testing::with_json(bytes, j);
    std::ofstream f(hostile, std::ios::binary);
    f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
  }
  const std::string tail = " --light " + light() + " --headless --cpu --size 16x16 -q";
  CommandResult r = run(player() + " " + hostile.string() + tail);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("TRL_SCHEMA_VALUE_RANGE"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/visibility"), std::string::npos) << r.out;
  for (const auto& [flag, code] : std::vector<std::pair<std::string, std::string>>{
           {"--max-decoded-bytes 1000", "TRL_LIMIT_DECODED_BYTES"},
           {"--max-decompressions 1", "TRL_LIMIT_DECOMPRESSIONS"},
           {"--max-atlas-texels 10", "TRL_LIMIT_ATLAS_TEXELS"},
           {"--max-host-bytes 1000", "TRL_LIMIT_HOST_BYTES"},
           {"--max-gpu-bytes 1000", "TRL_LIMIT_GPU_BYTES"}}) {
    r = run(player() + " " + obj() + tail + " " + flag);
    EXPECT_EQ(r.status, 1) << flag;
    EXPECT_NE(r.out.find(code), std::string::npos) << flag << ": " << r.out;
  }
  // The default budget holds the test archives.
  r = run(player() + " " + obj() + tail + " --out " + (data_dir() / "budget.exr").string());
  EXPECT_EQ(r.status, 0) << r.out;
}

// Bands stream after the first frame, and each is checked as it arrives: bad data in the last
// band of a visibility set ends the GL player's session with the validator's code and pointer
// (exit 1), not with a crash or an image of garbage.
TEST(PlayerHeadless, ABadLateBandEndsTheStreamingSessionWithItsCode) {
  const std::string name = "node id beyond the level in the last band of a visibility set";
  std::vector<uint8_t> bad;
  for (const trillium::testing::Variant& v : trillium::testing::damaged_corpus()) {
    if (v.name == name) bad = v.bytes;
  }
  ASSERT_FALSE(bad.empty()) << "corpus variant '" << name << "' is missing";
  const fs::path object = data_dir() / "late-band.glb", light = data_dir() / "late-band-light.glb";
  auto save = [](const fs::path& p, const std::vector<uint8_t>& b) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  };
  save(object, bad);
  save(light, format::light_archive_bytes(trillium::testing::synthetic_light()));
  const CommandResult r =
      run(player() + " " + object.string() + " --light " + light.string() +
          " --headless --size 16x16 -q --out " + (data_dir() / "late-band.exr").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("[TRL_DATA_NODE_RANGE]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("/bands/"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(data_dir() / "late-band.exr"));
}

// Memory stays bounded when measured, and the player agrees with the validator: on every corpus
// file (with its partner archive) under a hard address-space limit of 2 GiB, the headless player
// renders a 16 x 16 CPU frame of what the validator passes (exit 0) and exits 1 naming one of
// the validator's codes for what it refuses, within 30 s: no crash, hang or OOM kill.
TEST(PlayerHeadless, EveryCorpusFileEndsUnderA2GiBAddressSpaceLimit) {
  const std::vector<trillium::testing::Variant> corpus = trillium::testing::damaged_corpus();
  const std::vector<uint8_t> object =
      format::object_archive_bytes(trillium::testing::synthetic_object());
  const std::vector<uint8_t> light =
      format::light_archive_bytes(trillium::testing::synthetic_light());
  const fs::path dir = data_dir() / "corpus";
  fs::create_directories(dir);
  auto save = [](const fs::path& p, const std::vector<uint8_t>& b) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
  };
  save(dir / "object.glb", object);
  save(dir / "light.glb", light);
  size_t n = 0, rendered = 0;
  for (const trillium::testing::Variant& v : corpus) {
    validate::Options options;
    if (v.budget) options.budget = *v.budget;
    validate::Report report;
    report.files.push_back(validate::validate_bytes(v.bytes, v.name, options));
    const bool is_light = report.files[0].kind == format::ArchiveKind::kLight;
    const fs::path file = dir / (std::to_string(n++) + ".glb");
    save(file, v.bytes);
    fs::path partner = dir / (is_light ? "object.glb" : "light.glb");
    if (!is_light && !v.light.empty()) {
      partner = dir / (std::to_string(n - 1) + "-light.glb");
      save(partner, v.light);
    }
    report.files.push_back(validate::validate_file(partner, options, 1));
    validate::check_compatibility(report);
    const int expected = report.exit_status() == 0 ? 0 : 1;
    const std::string o = is_light ? partner.string() : file.string();
    const std::string l = is_light ? file.string() : partner.string();
    const trillium::testing::LimitedRun r = trillium::testing::run_limited(
        player() + " " + o + " --light " + l + " --headless --cpu --size 16x16 -q" +
            trillium::testing::budget_flags(v, true),
        uint64_t{2} << 30, 30);
    EXPECT_EQ(r.status, expected) << v.name << " (124: past 30 s, -1: killed)\n" << r.out;
    if (expected == 1) {
      // The player stops at its first error: it must be one the validator reports.
      bool named = false;
      for (const validate::FileReport& f : report.files) {
        for (const format::Finding& x : f.findings) {
          named |= x.severity == format::Severity::kError &&
                   r.out.find("[" + x.code + "]") != std::string::npos;
        }
      }
      for (const format::Finding& x : report.compatibility) {
        named |= x.severity == format::Severity::kError;  // the runtime words these itself
      }
      EXPECT_TRUE(named) << v.name << ": not a code of the validator's report\n" << r.out;
    }
    rendered += r.status == 0;
  }
  EXPECT_GT(n, 200u);
  EXPECT_GE(rendered, 8u);
}

TEST(PlayerWindow, RendersUnderXvfbAndTakesAScreenshot) {
  const std::string xvfb = TRILLIUM_XVFB_RUN;
  const bool ci = std::getenv("CI") != nullptr;
  if (xvfb.empty() || run(xvfb + " -a true").status != 0) {
    if (ci) FAIL() << "no X server could be started (xvfb-run) in CI";
    GTEST_SKIP() << "no X server can start here (xvfb-run missing or failing)";
  }
  const fs::path dir = data_dir() / "shots";
  fs::remove_all(dir);
  const CommandResult r =
      run(xvfb + " -a -s \"-screen 0 640x480x24\" " + player() + " " + obj() + " --light " +
          light() + " --light " + light_euler() + " --size 200x150 --camera " + kCamera +
          " --screenshot-after 3 --screenshot-dir " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const fs::path shot = dir / "trillium-player-000.png";
  ASSERT_TRUE(fs::exists(shot)) << r.out;
  const image::Image img = image::read_image(shot, false);
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 150);
  // Not empty: many distinct values, not all black.
  double sum = 0, sum2 = 0;
  for (float v : img.data) sum += v, sum2 += double(v) * v;
  const double n = double(img.data.size()), mean = sum / n;
  EXPECT_GT(mean, 0.02);
  EXPECT_GT(sum2 / n - mean * mean, 1e-3);
}

}  // namespace
}  // namespace trillium
