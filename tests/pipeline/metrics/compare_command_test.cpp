// The `trillium compare` tool itself: exit status with and without --fail thresholds, the JSON
// report, the error picture, and errors.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "tests/support/run_command.h"
#include "tests/support/scratch_test.h"

namespace trillium {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status;
  std::string out;
};

Outcome run(const std::string& args) {
  testing::CommandResult r = testing::run_command(
      std::string(TRILLIUM_BINARY_DIR) + "/bin/trillium compare " + args, testing::Stderr::kMerge);
  return {r.status, std::move(r.out)};
}

class CompareCommand : public testing::ScratchTest {
 protected:
  CompareCommand() : ScratchTest("trillium_compare_") {}
  void SetUp() override {
    ScratchTest::SetUp();
    image::Image ref(32, 32, 3), test(32, 32, 3);
    for (size_t i = 0; i < ref.data.size(); ++i) {
      ref.data[i] = 0.25f + 0.5f * float(i % 7) / 7.0f;
      test.data[i] = ref.data[i] + 0.01f;  // RMSE 0.01: PSNR = 20 log10(P / 0.01) ~ 37 dB
    }
    image::write_exr(dir_ / "ref.exr", ref);
    image::write_exr(dir_ / "test.exr", test);
  }
  // A quoted path, built by appending (GCC 12 reports a false -Wrestrict for "'" + string).
  std::string f(const char* name) const {
    std::string q(1, '\'');
    q += (dir_ / name).string();
    q += '\'';
    return q;
  }
};

TEST_F(CompareCommand, ReportsAndPassesWithoutThresholds) {
  const Outcome r = run(f("test.exr") + " " + f("ref.exr"));
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("PSNR linear"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("pbr-neutral"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("99.5th percentile"), std::string::npos) << r.out;
}

TEST_F(CompareCommand, FailThresholdsSetTheExitStatus) {
  EXPECT_EQ(run(f("test.exr") + " " + f("ref.exr") + " --fail-psnr 30").status, 0);
  const Outcome fail = run(f("test.exr") + " " + f("ref.exr") + " --fail-psnr 50");
  EXPECT_EQ(fail.status, 1) << fail.out;
  EXPECT_NE(fail.out.find("FAIL: PSNR"), std::string::npos) << fail.out;
  EXPECT_EQ(run(f("test.exr") + " " + f("ref.exr") + " --fail-relmse 1e-6").status, 1);
  EXPECT_EQ(run(f("test.exr") + " " + f("ref.exr") + " --fail-relmse 1e-2").status, 0);
  EXPECT_EQ(run(f("test.exr") + " " + f("ref.exr") + " --fail-mean-ratio 0.001").status, 1);
  EXPECT_EQ(run(f("ref.exr") + " " + f("ref.exr") + " --fail-psnr 200 --fail-ssim 1").status, 0);
}

TEST_F(CompareCommand, JsonAndErrorPicture) {
  const Outcome r = run(f("test.exr") + " " + f("ref.exr") + " --json -o " + f("diff.png"));
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["rmse"].get<double>(), 0.01, 1e-6);
  EXPECT_EQ(j["pixels"].get<int>(), 32 * 32);
  EXPECT_EQ(j["psnr_display"]["tone_mapper"], "pbr-neutral");
  EXPECT_TRUE(j["failed"].empty());
  const image::Image pic = image::read_image(dir_ / "diff.png", false);
  EXPECT_EQ(pic.width, 32);
  EXPECT_EQ(image::read_image_metadata(dir_ / "diff.png").count("scale"), 1u);
}

TEST_F(CompareCommand, ErrorsExitNonZero) {
  image::write_exr(dir_ / "small.exr", image::Image(8, 8, 3));
  const Outcome size = run(f("small.exr") + " " + f("ref.exr"));
  EXPECT_EQ(size.status, 1);
  EXPECT_NE(size.out.find("trillium: error: image sizes differ"), std::string::npos) << size.out;
  EXPECT_NE(run(f("test.exr") + " " + f("ref.exr") + " --no-such-flag").status, 0);
  EXPECT_NE(run(f("test.exr") + " " + f("missing.exr")).status, 0);
  EXPECT_NE(run(f("test.exr") + " " + f("ref.exr") + " --tonemap reinhard").status, 0);
}

}  // namespace
}  // namespace trillium
