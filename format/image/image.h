// Linear floating-point images and their files.
//
// Layout: row-major, row 0 at the top (as stored on disk), channels interleaved:
//   value(x, y, c) = data[(size_t(y) * width + x) * channels + c]
// Values are linear radiance in the file's units; nothing is clamped or tone-mapped here.
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace trillium::image {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 3;  // 1 (Y), 3 (RGB) or 4 (RGBA)
  std::vector<float> data;

  Image() = default;
  Image(int w, int h, int c) : width(w), height(h), channels(c), data(size_t(w) * h * c, 0.0f) {}
  float& at(int x, int y, int c) { return data[(size_t(y) * width + x) * channels + c]; }
  float at(int x, int y, int c) const { return data[(size_t(y) * width + x) * channels + c]; }
  size_t pixel_count() const { return size_t(width) * height; }
};

// Raised for unreadable or invalid image files; what() names the file and the problem.
class ImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads .exr (OpenEXR: half/float/uint, RGB(A) or Y channels, scanline or tiled), .hdr (Radiance
// RGBE) and .png/.jpg (8/16-bit; decoded from sRGB to linear when srgb_to_linear is true).
// Throws ImageError naming the file on failure.
//
// EXR channel layouts, in order of preference: R G B [A]; a layer's <layer>.R/.G/.B [.A] (the
// first layer, in name order, that has all three); Y [A] with RY/BY (luminance-chroma, decoded
// to RGB[A]); Y [A]; any single channel. A missing A is not invented: channels is 3. The image
// is the file's data window. PNG/JPEG grey images give 1 channel, grey+alpha gives RGBA; alpha
// is never sRGB-decoded.
Image read_image(const std::filesystem::path& file, bool srgb_to_linear = true);

// String metadata written as EXR header attributes or PNG tEXt chunks (e.g. "tonemap").
using Metadata = std::map<std::string, std::string>;

// Writes a linear float EXR (32-bit float channels, R G B [A], ZIP compression). Atomic: written
// to a temporary file beside the target, then renamed.
void write_exr(const std::filesystem::path& file, const Image& img, const Metadata& meta = {});
// Writes an 8-bit PNG of already display-encoded values in [0, 1] (clamped, rounded). Atomic.
void write_png(const std::filesystem::path& file, const Image& display, const Metadata& meta = {});
// Writes a Radiance RGBE .hdr of linear RGB values (1-channel images are written grey; alpha is
// dropped; negative values become 0, as RGBE has no sign). Atomic.
void write_hdr(const std::filesystem::path& file, const Image& linear);
// Writes by extension: .exr as linear float, .hdr as RGBE, .png through tonemap_to_display with
// the mapper named by meta["tonemap"] (default Khronos PBR Neutral), which is recorded in the
// file's "tonemap" text chunk. Throws ImageError for any other extension.
void write_image(const std::filesystem::path& file, const Image& linear, const Metadata& meta = {});

// The string metadata of an .exr (string header attributes) or a .png (tEXt chunks); empty for
// other formats. Reads only the header (EXR) or the chunk list (PNG).
Metadata read_image_metadata(const std::filesystem::path& file);

}  // namespace trillium::image
