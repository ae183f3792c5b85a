#include "format/io/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace trillium::format {
namespace {

std::runtime_error io_error(const std::filesystem::path& target, const char* what) {
  return std::runtime_error(target.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target) : target_(std::move(target)) {
  const std::filesystem::path dir =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  // Built by appending: GCC 12 misreports operator+ on short literals (-Wrestrict).
  std::string name(1, '.');
  name.append(target_.filename().string()).append(".trillium-XXXXXX");
  const std::string pattern = (dir / name).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  fd_ = ::mkostemp(buf.data(), O_CLOEXEC);
  if (fd_ < 0) throw io_error(target_, "cannot create a temporary file beside it");
  temp_ = buf.data();
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::write(std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw io_error(target_, "write failed");
    done += static_cast<size_t>(n);
  }
  written_ += bytes.size();
}

void AtomicFile::commit() {
  // mkstemp creates 0600; archives are meant to be shared (querying the umask is not
  // thread-safe, so the usual 0644 is used).
  if (::fchmod(fd_, 0644) != 0) throw io_error(target_, "chmod failed");
  if (::fsync(fd_) != 0) throw io_error(target_, "fsync failed");
  if (::close(fd_) != 0) {
    fd_ = -1;
    throw io_error(target_, "close failed");
  }
  fd_ = -1;
  if (::rename(temp_.c_str(), target_.c_str()) != 0) throw io_error(target_, "rename failed");
  committed_ = true;
  const std::filesystem::path dir =
      target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {  // best effort: the rename itself is already atomic
    ::fsync(dfd);
    ::close(dfd);
  }
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  AtomicFile file(target);
  write(file.temp_path());
  file.commit();
}

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes) {
  AtomicFile file(target);
  file.write({reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()});
  file.commit();
}

}  // namespace trillium::format
