// Shared by the scene tests: a scratch folder with files, and error capture.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "format/scene/scene.h"
#include "tests/support/scratch_test.h"

namespace trillium::scene::testing {

class ScratchDir : public trillium::testing::ScratchTest {
 protected:
  ScratchDir() : ScratchTest("trillium_scene_") {}
  void SetUp() override {
    ScratchTest::SetUp();
    old_cwd_ = std::filesystem::current_path();
    // Messages name the scene file as given; loading "scene.json" from here keeps them short.
    std::filesystem::current_path(dir_);
  }
  void TearDown() override {
    std::filesystem::current_path(old_cwd_);
    ScratchTest::TearDown();
  }
  // The SceneError message of loading `name`, or "no error".
  std::string error_of(const std::string& name) {
    try {
      load_scene(name);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "no error";
  }
  std::filesystem::path old_cwd_;
};

}  // namespace trillium::scene::testing
