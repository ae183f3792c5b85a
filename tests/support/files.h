// Files in tests (header-only): a scratch directory that lives as long as the test needs it, and
// a file's whole contents.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>
#include <utility>

namespace trillium::testing {

// A fresh, empty directory, removed with its contents at destruction (kept when the environment
// sets TRILLIUM_KEEP_TEMP, to look at what a failing test wrote).
class ScratchDir {
 public:
  struct At {
    std::filesystem::path path;
  };

  // <build>/tests/scratch/<name>
  explicit ScratchDir(const std::string& name)
      : ScratchDir(At{std::filesystem::path(TRILLIUM_BINARY_DIR) / "tests" / "scratch" / name}) {}
  // Exactly at.path, for tests that choose where (the system temporary directory, say).
  explicit ScratchDir(At at) : path_(std::move(at.path)) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!std::getenv("TRILLIUM_KEEP_TEMP")) std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The bytes of `file` ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace trillium::testing
