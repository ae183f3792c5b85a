// An output file that appears at its path complete or not at all.
//
// Bytes go to a temporary file in the target's directory (".<name>.trillium-XXXXXX", same file
// system, so the final rename is atomic); commit() flushes it to disk (fsync), renames it over the
// target and syncs the directory, so after commit() returns the archive survives a power cut, and
// before it no reader can see a partial archive. Destroying an uncommitted AtomicFile removes the
// temporary file; a killed process may leave one behind, never a half-written target.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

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
  // Where the bytes are until commit() (for reading them back before committing).
  const std::filesystem::path& temp_path() const { return temp_; }

 private:
  std::filesystem::path target_, temp_;
  int fd_ = -1;
  uint64_t written_ = 0;
  bool committed_ = false;
};

}  // namespace trillium::format
