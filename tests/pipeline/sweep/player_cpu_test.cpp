// trillium-player --headless --cpu (samples/player/headless_cpu.cpp), which the sweep times:
// the image equals cpu::CpuEvaluator's of the same files exactly (the evaluator is
// deterministic), the JSON reports one wall time per frame and their median, --cpu without
// --headless is refused.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/scene/resident_scene.h"
#include "tests/support/run_command.h"

namespace trillium {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;
Result run(const std::string& cmd, bool merge_stderr) {
  return testing::run_command(cmd, merge_stderr);
}

TEST(PlayerCpu, ImageIsTheEvaluatorsAndFramesAreTimed) {
  const fs::path dir =
      fs::path(::testing::TempDir()) / ("trillium-player-cpu-" + std::to_string(getpid()));
  const Result w = run(std::string(TRILLIUM_WRITE_ARCHIVES) + " " + dir.string(), true);
  ASSERT_EQ(w.status, 0) << w.out;
  const std::string obj = (dir / "object.glb").string(), light = (dir / "light.glb").string();
  const fs::path exr = dir / "cpu.exr";
  const Result r = run(std::string(TRILLIUM_PLAYER) + " " + obj + " --light " + light +
                           " --headless --cpu --json --size 40x30 --camera 1.5,1.15,2.1,0,0.35,0,50"
                           " --mode wavelet-lookup --frames 3 --out " +
                           exr.string(),
                       false);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["device"], "cpu");
  ASSERT_EQ(j["frame_ms"].size(), 3u);
  for (const auto& f : j["frame_ms"]) EXPECT_GT(f.get<double>(), 0.0);
  const double a = j["frame_ms"][1], b = j["frame_ms"][2];
  EXPECT_DOUBLE_EQ(j["cpu_ms_median"].get<double>(), 0.5 * (a + b));  // first frame left out
  EXPECT_EQ(j["width"], 40);

  const image::Image img = image::read_image(exr);
  runtime::ResidentScene scene = runtime::load_resident_scene(obj, {light});
  cpu::CpuEvaluator ev(scene);
  runtime::ShadingOptions o;
  o.mode = runtime::ShadingMode::kWaveletLookup;
  o.env_rotation_deg = scene.lights[0].default_rotation_deg;
  o.intensity = scene.lights[0].default_intensity;
  runtime::ImageSpec spec;
  spec.width = 40;
  spec.height = 30;
  spec.camera.position = {1.5, 1.15, 2.1};
  spec.camera.target = {0, 0.35, 0};
  spec.camera.fov_y_deg = 50;
  const image::Image ref = ev.render(o, spec);
  ASSERT_EQ(img.channels, 4);
  ASSERT_EQ(img.data.size(), ref.data.size());
  size_t covered = 0;
  for (size_t i = 0; i < ref.data.size(); ++i) EXPECT_EQ(img.data[i], ref.data[i]) << i;
  for (size_t p = 0; p < img.pixel_count(); ++p) covered += img.data[p * 4 + 3] > 0;
  EXPECT_GT(covered, 100u);
  fs::remove_all(dir);
}

TEST(PlayerCpu, NeedsHeadless) {
  const Result r = run(std::string(TRILLIUM_PLAYER) + " a.glb --light b.glb --cpu", true);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--cpu needs --headless"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace trillium
