// `trillium generate`, run as a program: --help lists every generator and flag, errors exit
// non-zero with the reason, --json reports the files, and the bytes do not depend on --threads.

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/pipeline/generate/test_util.h"
#include "tests/support/run_command.h"

namespace trillium::testing {
namespace {

const std::string kTool = std::string(TRILLIUM_BINARY_DIR) + "/bin/trillium";

using ToolRun = testing::CommandResult;  // stdout and stderr

ToolRun run(const std::string& args) {
  return testing::run_command(kTool + " " + args, true);
}

TEST(GenerateCli, HelpListsGeneratorsAndFlags) {
  const ToolRun r = run("generate --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s :
       {"sphere-box",     "direction-map",   "furnace",       "textured-floor", "floor-tiles",
        "constant",       "sun-sky",         "direction",     "--size",         "--env-size",
        "--texture-size", "--sun-elevation", "--sun-azimuth", "--radius",       "--ratio",
        "--sky",          "--radiance",      "--threads",     "--json",         "--quiet",
        "--progress",     "Defaults:"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

TEST(GenerateCli, ErrorsExitNonZero) {
  TempDir dir;
  const std::string o = " -o " + (dir / "x").string();
  ToolRun r = run("generate nonesuch" + o);
  EXPECT_NE(r.status, 0);
  r = run("generate furnace" + o + " --ratio 3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("furnace: --ratio does not apply"), std::string::npos) << r.out;
  r = run("generate furnace" + o + " --no-such-flag");
  EXPECT_NE(r.status, 0);
  r = run("generate sun-sky -o " + (dir / "s.png").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(".exr"), std::string::npos) << r.out;
  r = run("generate sun-sky -o " + (dir / "s.exr").string() + " --size 10x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--size"), std::string::npos) << r.out;
  r = run("generate constant -o " + (dir / "c.exr").string() + " --radiance 1,2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--radiance"), std::string::npos) << r.out;
}

TEST(GenerateCli, JsonReportAndThreadIndependentBytes) {
  TempDir dir;
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  const std::string args =
      " --size 300 --sun-elevation 60 --radius 0.25 --ratio 1e6 --sky 0.5,0.6,0.7";
  const ToolRun r = run("generate sun-sky -o " + a + args + " --threads 1 --json -q");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["generator"], "sun-sky");
  ASSERT_EQ(j["files"].size(), 1u);
  EXPECT_EQ(j["files"][0]["width"], 300);
  EXPECT_EQ(j["files"][0]["height"], 150);
  EXPECT_EQ(j["files"][0]["role"], "environment");
  ASSERT_EQ(run("generate sun-sky -o " + b + args + " --threads 2 -q").status, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  const image::Image m = image::read_image(a);
  EXPECT_NEAR(m.at(0, 149, 2), 0.7f, 0.0f);  // the sky, far from the sun
  // A scene into a folder: the report lists the meshes with their counts.
  const ToolRun s = run("generate sphere-box -o " + (dir / "sb").string() + " --json -q");
  ASSERT_EQ(s.status, 0) << s.out;
  const nlohmann::json js = nlohmann::json::parse(s.out);
  ASSERT_EQ(js["files"].size(), 3u);
  EXPECT_EQ(js["files"][0]["triangles"], 20480);
  EXPECT_EQ(js["files"][2]["role"], "scene");
}

}  // namespace
}  // namespace trillium::testing
