// Random access to an archive's bytes: a file read with positional reads (pread, so concurrent
// readers on other threads need no lock and a file truncated under us gives a short read, never
// a SIGBUS as a memory map would), or bytes already in memory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace trillium::format {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Copies [offset, offset + out.size()) into out; false when that range is not all there.
  // Thread-safe.
  virtual bool read(uint64_t offset, std::span<uint8_t> out) const = 0;
  // The bytes themselves when they are in memory (empty otherwise): lets readers skip a copy.
  virtual std::span<const uint8_t> memory() const { return {}; }
};

// Opens a file for reading; throws std::runtime_error naming the file and the OS error.
std::shared_ptr<ByteSource> open_file_source(const std::filesystem::path& path);
std::shared_ptr<ByteSource> memory_source(std::vector<uint8_t> bytes);
// A view of bytes the caller keeps alive for the source's lifetime.
std::shared_ptr<ByteSource> borrowed_source(std::span<const uint8_t> bytes);

}  // namespace trillium::format
