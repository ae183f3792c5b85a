// Helpers shared by the generate tests: a fresh temporary folder per test (and, from
// tests/support/files.h, slurp() for file bytes).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace trillium::testing {

// A folder under the system temporary directory, unique to this process and test.
inline std::filesystem::path generate_test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';  // parameterised tests are named "Suite/Test/0"
  return std::filesystem::temp_directory_path() /
         ("trillium_generate_" + std::to_string(::getpid()) + "_" + name);
}

class TempDir : public ScratchDir {
 public:
  TempDir() : ScratchDir(At{generate_test_dir()}) {}
};

}  // namespace trillium::testing
