// Atomic file output: content is written to a temporary file beside the target (same directory,
// so the same file system) and renamed over the target only once it is complete, so a failure or
// a kill never leaves a half-written file at the target path. A failed write removes its
// temporary file; a killed process may leave one behind, named ".<target name>.tmp-<pid>-<n>".
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace trillium::image {

// Calls write(temporary_path), which must create and fully write that file (it may throw), then
// renames it to target. Throws std::runtime_error naming the target when the rename fails;
// rethrows what write threw. The target's directory must exist.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

// Writes bytes to target atomically (binary, exact bytes). Throws std::runtime_error naming the
// file on an I/O error.
void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

}  // namespace trillium::image
