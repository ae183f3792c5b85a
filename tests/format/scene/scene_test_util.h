// Shared by the scene tests: a scratch folder with files, and error capture.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "format/scene/scene.h"

namespace trillium::scene::testing {

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("trillium_scene_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    old_cwd_ = std::filesystem::current_path();
    // Messages name the scene file as given; loading "scene.json" from here keeps them short.
    std::filesystem::current_path(dir_);
  }
  void TearDown() override {
    std::filesystem::current_path(old_cwd_);
    std::filesystem::remove_all(dir_);
  }
  void write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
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
  std::filesystem::path dir_, old_cwd_;
};

}  // namespace trillium::scene::testing
