// Internal: one reader/writer per file format, behind image.h's dispatch by extension.
#pragma once

#include <filesystem>
#include <string>

#include "format/image/image.h"

namespace trillium::image::detail {

Image read_exr(const std::filesystem::path& file);
void write_exr_file(const std::filesystem::path& tmp, const Image& img, const Metadata& meta);
Metadata read_exr_metadata(const std::filesystem::path& file);

Image read_radiance_hdr(const std::filesystem::path& file);
Image read_ldr(const std::filesystem::path& file, bool srgb_to_linear);  // PNG, JPEG
// Encoded file contents (exact bytes), for an atomic write by the caller.
std::string encode_png(const Image& display, const Metadata& meta, const std::string& file);
std::string encode_radiance_hdr(const Image& linear, const std::string& file);
Metadata read_png_metadata(const std::filesystem::path& file);

// Lower-case extension including the dot (".exr").
std::string extension_of(const std::filesystem::path& file);

}  // namespace trillium::image::detail
