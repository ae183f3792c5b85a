// OpenEXR reading and writing. Reading goes through Imf::InputFile, which serves scanline and
// tiled files alike and converts half/uint samples to float in the frame buffer.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>

#include <array>
#include <exception>
#include <set>
#include <string>
#include <vector>

#include "format/image/image_formats.h"

namespace trillium::image::detail {
namespace {

struct Layout {
  std::vector<std::string> sources;  // EXR channel per image channel ("" = copy of channel 0)
  int channels = 0;
  bool luminance_chroma = false;
};

std::string list_channels(const Imf::ChannelList& cl) {
  std::string s;
  for (auto it = cl.begin(); it != cl.end(); ++it)
    s += (s.empty() ? "" : ", ") + std::string(it.name());
  return s.empty() ? "none" : s;
}

Layout choose_layout(const Imf::ChannelList& cl, const std::filesystem::path& file) {
  auto has = [&](const std::string& n) { return cl.findChannel(n) != nullptr; };
  Layout l;
  if (has("R") && has("G") && has("B")) {
    l.sources = {"R", "G", "B"};
    if (has("A")) l.sources.push_back("A");
  } else if (has("Y") && (has("RY") || has("BY"))) {
    l.luminance_chroma = true;
    l.channels = has("A") ? 4 : 3;
    return l;
  } else if (has("Y")) {
    l.sources = {"Y"};
    if (has("A")) l.sources = {"Y", "", "", "A"};
  } else {
    std::set<std::string> layers;
    cl.layers(layers);
    for (const std::string& layer : layers) {
      if (has(layer + ".R") && has(layer + ".G") && has(layer + ".B")) {
        l.sources = {layer + ".R", layer + ".G", layer + ".B"};
        if (has(layer + ".A")) l.sources.push_back(layer + ".A");
        break;
      }
    }
    if (l.sources.empty()) {
      int count = 0;
      for (auto it = cl.begin(); it != cl.end(); ++it) ++count;
      if (count != 1) {
        throw ImageError(file.string() + ": no R, G, B, Y or single channel to read (channels: " +
                         list_channels(cl) + ")");
      }
      l.sources = {cl.begin().name()};
    }
  }
  for (const std::string& s : l.sources) {
    if (s.empty()) continue;
    const Imf::Channel& c = *cl.findChannel(s);
    if (c.xSampling != 1 || c.ySampling != 1) {
      throw ImageError(file.string() + ": channel " + s + " is subsampled (" +
                       std::to_string(c.xSampling) + "x" + std::to_string(c.ySampling) +
                       "), which is only supported for RY/BY");
    }
  }
  l.channels = static_cast<int>(l.sources.size());
  return l;
}

Image read_luminance_chroma(const std::filesystem::path& file, int channels) {
  Imf::RgbaInputFile in(file.c_str());
  const Imath::Box2i dw = in.dataWindow();
  const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
  std::vector<Imf::Rgba> px(size_t(w) * h);
  // RgbaInputFile addresses pixels by absolute coordinates from a base pointer (the library's
  // idiom); the data window is almost always at the origin.
  in.setFrameBuffer(px.data() - dw.min.x - ptrdiff_t(dw.min.y) * w, 1, w);
  in.readPixels(dw.min.y, dw.max.y);
  Image img(w, h, channels);
  for (size_t i = 0; i < px.size(); ++i) {
    img.data[i * channels + 0] = px[i].r;
    img.data[i * channels + 1] = px[i].g;
    img.data[i * channels + 2] = px[i].b;
    if (channels == 4) img.data[i * channels + 3] = px[i].a;
  }
  return img;
}

}  // namespace

Image read_exr(const std::filesystem::path& file) {
  try {
    Imf::InputFile in(file.c_str());
    const Imf::Header& header = in.header();
    const Layout layout = choose_layout(header.channels(), file);
    if (layout.luminance_chroma) return read_luminance_chroma(file, layout.channels);

    const Imath::Box2i dw = header.dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    if (w <= 0 || h <= 0) throw ImageError(file.string() + ": empty data window");
    Image img(w, h, layout.channels);
    Imf::FrameBuffer fb;
    const size_t xs = sizeof(float) * layout.channels, ys = xs * w;
    for (int c = 0; c < layout.channels; ++c) {
      if (layout.sources[c].empty()) continue;
      fb.insert(layout.sources[c],
                Imf::Slice::Make(Imf::FLOAT, img.data.data() + c, dw, xs, ys, 1, 1, 0.0));
    }
    in.setFrameBuffer(fb);
    in.readPixels(dw.min.y, dw.max.y);
    // Y + A: the grey value is replicated to G and B.
    for (int c = 1; c < layout.channels; ++c) {
      if (!layout.sources[c].empty()) continue;
      for (size_t i = 0; i < img.pixel_count(); ++i) {
        img.data[i * layout.channels + c] = img.data[i * layout.channels];
      }
    }
    return img;
  } catch (const ImageError&) {
    throw;
  } catch (const std::exception& e) {
    throw ImageError(file.string() + ": cannot read OpenEXR file: " + e.what());
  }
}

void write_exr_file(const std::filesystem::path& tmp, const Image& img, const Metadata& meta) {
  static const std::array<std::vector<std::string>, 5> kNames = {
      std::vector<std::string>{}, {"Y"}, {}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  if (img.channels < 1 || img.channels > 4 || kNames[img.channels].empty()) {
    throw ImageError(tmp.string() + ": cannot write " + std::to_string(img.channels) +
                     "-channel images (1, 3 or 4)");
  }
  Imf::Header header(img.width, img.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const auto& [key, value] : meta) {
    if (header.find(key) != header.end()) {
      throw ImageError(tmp.string() + ": metadata key '" + key + "' is a reserved EXR attribute");
    }
    header.insert(key, Imf::StringAttribute(value));
  }
  const std::vector<std::string>& names = kNames[img.channels];
  for (const std::string& n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
  Imf::FrameBuffer fb;
  const size_t xs = sizeof(float) * img.channels, ys = xs * img.width;
  for (int c = 0; c < img.channels; ++c) {
    fb.insert(names[c],
              Imf::Slice::Make(Imf::FLOAT, img.data.data() + c, header.dataWindow(), xs, ys));
  }
  Imf::OutputFile out(tmp.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(img.height);
}

Metadata read_exr_metadata(const std::filesystem::path& file) {
  try {
    Imf::InputFile in(file.c_str());
    Metadata meta;
    for (auto it = in.header().begin(); it != in.header().end(); ++it) {
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute())) {
        meta[it.name()] = s->value();
      }
    }
    return meta;
  } catch (const std::exception& e) {
    throw ImageError(file.string() + ": cannot read OpenEXR header: " + e.what());
  }
}

}  // namespace trillium::image::detail
