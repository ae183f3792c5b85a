// Dispatch by extension and the atomic-write wrapper around each encoder.
#include <algorithm>
#include <cctype>
#include <string>

#include "format/image/image.h"
#include "format/image/image_formats.h"
#include "format/image/tonemap.h"
#include "format/io/atomic_file.h"

namespace trillium::image {
namespace detail {

std::string extension_of(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace detail
namespace {

void check_shape(const std::filesystem::path& file, const Image& img) {
  if (img.width <= 0 || img.height <= 0 ||
      img.data.size() != img.pixel_count() * size_t(std::max(img.channels, 0))) {
    throw ImageError(file.string() + ": invalid image (" + std::to_string(img.width) + "x" +
                     std::to_string(img.height) + "x" + std::to_string(img.channels) + ", " +
                     std::to_string(img.data.size()) + " values)");
  }
}

// Rethrows I/O failures of the atomic writer (std::runtime_error) as ImageError.
template <class F>
void as_image_error(const std::filesystem::path& file, F&& f) {
  try {
    f();
  } catch (const ImageError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    // Messages from the atomic writer already start with the file name.
    throw ImageError(what.rfind(file.string(), 0) == 0 ? what : file.string() + ": " + what);
  }
}

}  // namespace

Image read_image(const std::filesystem::path& file, bool srgb_to_linear) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw ImageError(file.string() + ": file not found");
  }
  const std::string ext = detail::extension_of(file);
  if (ext == ".exr") return detail::read_exr(file);
  if (ext == ".hdr" || ext == ".pic") return detail::read_radiance_hdr(file);
  if (ext == ".png" || ext == ".jpg" || ext == ".jpeg")
    return detail::read_ldr(file, srgb_to_linear);
  throw ImageError(file.string() + ": unsupported image format '" + ext +
                   "' (supported: .exr, .hdr, .png, .jpg)");
}

void write_exr(const std::filesystem::path& file, const Image& img, const Metadata& meta) {
  check_shape(file, img);
  as_image_error(file, [&] {
    format::write_atomically(
        file, [&](const std::filesystem::path& tmp) { detail::write_exr_file(tmp, img, meta); });
  });
}

void write_png(const std::filesystem::path& file, const Image& display, const Metadata& meta) {
  check_shape(file, display);
  as_image_error(file, [&] {
    format::write_file_atomically(file, detail::encode_png(display, meta, file.string()));
  });
}

void write_hdr(const std::filesystem::path& file, const Image& linear) {
  check_shape(file, linear);
  as_image_error(file, [&] {
    format::write_file_atomically(file, detail::encode_radiance_hdr(linear, file.string()));
  });
}

void write_image(const std::filesystem::path& file, const Image& linear, const Metadata& meta) {
  const std::string ext = detail::extension_of(file);
  if (ext == ".exr") return write_exr(file, linear, meta);
  if (ext == ".hdr") return write_hdr(file, linear);
  if (ext == ".png") {
    Metadata m = meta;
    ToneMapper mapper = ToneMapper::kPbrNeutral;
    double stops = 0.0;
    try {
      if (auto it = m.find("tonemap"); it != m.end()) mapper = parse_tone_mapper(it->second);
      if (auto it = m.find("exposure"); it != m.end()) stops = std::stod(it->second);
    } catch (const std::exception& e) {
      throw ImageError(file.string() + ": bad metadata: " + e.what());
    }
    m["tonemap"] = std::string(tone_mapper_name(mapper));
    m["transfer"] = "sRGB";
    return write_png(file, tonemap_to_display(linear, mapper, stops), m);
  }
  throw ImageError(file.string() + ": cannot write '" + ext + "' images (use .exr, .hdr or .png)");
}

Metadata read_image_metadata(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw ImageError(file.string() + ": file not found");
  }
  const std::string ext = detail::extension_of(file);
  if (ext == ".exr") return detail::read_exr_metadata(file);
  if (ext == ".png") return detail::read_png_metadata(file);
  return {};
}

}  // namespace trillium::image
