// A GoogleTest fixture with a fresh scratch directory per test (tests/support/files.h's
// ScratchDir), for the suites whose tests each write files of their own.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace trillium::testing {

class ScratchTest : public ::testing::Test {
 protected:
  // The directory is <gtest's TempDir()>/<prefix><the test's name>.
  explicit ScratchTest(std::string prefix) : prefix_(std::move(prefix)) {}

  void SetUp() override {
    scratch_.emplace(ScratchDir::At{
        std::filesystem::path(::testing::TempDir()) /
        (prefix_ + ::testing::UnitTest::GetInstance()->current_test_info()->name())});
    dir_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }

  // Writes `bytes` to dir_/name (folders created as needed); returns the file's path.
  std::filesystem::path write(const std::string& name, const std::string& bytes) {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
  std::optional<ScratchDir> scratch_;
};

}  // namespace trillium::testing
