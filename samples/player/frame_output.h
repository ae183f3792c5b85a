// Writing a headless frame (GL or CPU) to --out: `.exr` is linear RGBA (A = coverage) with an
// sRGB PNG preview beside it (same name, .png), as `trillium reference` writes; `.png` is the
// tone-mapped sRGB image alone. The tone mapper and exposure are the session's.
#pragma once

#include <filesystem>
#include <string>

#include "format/image/image.h"
#include "runtime/scene/shading_options.h"

namespace trillium::player {

// Returns the preview's path ("" when `out` is itself a PNG). Throws std::invalid_argument for
// another extension, std::runtime_error naming the file on an I/O error (writes are atomic).
std::string write_frame(const std::filesystem::path& out, const image::Image& linear,
                        const runtime::ShadingOptions& shading, int ssaa,
                        const std::string& software);

}  // namespace trillium::player
