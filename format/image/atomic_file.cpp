#include "format/image/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace trillium::image {
namespace {

// Unique per process (pid) and per call (counter), so concurrent writers of the same target in
// one or several processes never share a temporary file.
std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  static std::atomic<unsigned> counter{0};
  // Appended piece by piece: GCC 12 reports a false -Wrestrict for "." + std::string.
  std::string name = ".";
  name += target.filename().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  return target.parent_path() / name;
}

}  // namespace

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  const std::filesystem::path tmp = temporary_path_for(target);
  try {
    write(tmp);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(target.string() + ": cannot replace the file: " + ec.message());
  }
}

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  write_atomically(target, [&](const std::filesystem::path& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) {
      throw std::runtime_error(target.string() + ": cannot create " + tmp.string() + ": " +
                               std::strerror(errno));
    }
    const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
    // fflush + fsync before the rename: otherwise a crash shortly after could leave a renamed
    // but empty file on some file systems.
    const bool ok = written == bytes.size() && std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
    const int err = errno;
    if (std::fclose(f) != 0 || !ok) {
      throw std::runtime_error(target.string() + ": write failed: " + std::strerror(err));
    }
  });
}

}  // namespace trillium::image
