// Output files that appear at their path complete or not at all: archives, images, and the
// pipeline's PLY, SVG, CSV, JSON and depfile writers all write through these.
//
// Bytes go to a temporary file in the target's directory (".<name>.trillium-XXXXXX", same file
// system, so the final rename is atomic); commit() flushes it to disk (fsync), renames it over the
// target and syncs the directory, so after commit() returns the file survives a power cut, and
// before it no reader can see a partial file. Destroying an uncommitted AtomicFile removes the
// temporary file; a killed process may leave one behind, never a half-written target.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

namespace trillium::format {

class AtomicFile {
 public:
  // Throws std::runtime_error naming the target when the temporary file cannot be created.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::span<const uint8_t> bytes);  // throws std::runtime_error on an I/O error
  void commit();
  uint64_t bytes_written() const { return written_; }
  // Where the bytes are until commit() (for reading them back before committing, or for a
  // library that writes a file by name into it).
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  std::filesystem::path target_, temp_;
  int fd_ = -1;
  uint64_t written_ = 0;
  bool committed_ = false;
};

// Calls write(temporary_path), which must fully write that (existing, empty) file in place by
// name (it may throw), then commits it as AtomicFile::commit() does. Rethrows what write threw,
// leaving no temporary file; throws std::runtime_error naming the target on an I/O error. The
// target's directory must exist.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes bytes to target atomically (binary, exact bytes). Throws std::runtime_error naming the
// file on an I/O error.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace trillium::format
