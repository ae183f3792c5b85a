// The real sample assets for tests: samples/assets.sh installs them into <build>/samples-assets
// (from libcgal-demo and blender-data, which ./run setup installs; without them it fails, and so
// does every test that registers the environment below).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace trillium::samples {

inline const std::filesystem::path kSampleAssets =
    std::filesystem::path(TRILLIUM_BINARY_DIR) / "samples-assets";

// samples/assets.sh <build>/samples-assets --trillium <build>/bin/trillium, stderr to stdout.
// (Built piece by piece: GCC 12 reports a false -Wrestrict for "\"" + std::string.)
inline std::string assets_command() {
  std::string cmd = "'";
  cmd += (std::filesystem::path(TRILLIUM_SOURCE_DIR) / "samples" / "assets.sh").string();
  cmd += "' '";
  cmd += kSampleAssets.string();
  cmd += "' --trillium '";
  cmd += TRILLIUM_BINARY_DIR;
  cmd += "/bin/trillium' 2>&1";
  return cmd;
}

// Runs assets.sh once per test process, before the first test.
class AssetsScript : public ::testing::Environment {
 public:
  void SetUp() override {
    const std::string cmd = assets_command();
    const int s = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(s) && WEXITSTATUS(s) == 0)
        << "samples/assets.sh failed (" << cmd << "): are libcgal-demo and blender-data "
        << "installed? ./run setup installs them";
  }
};

}  // namespace trillium::samples
