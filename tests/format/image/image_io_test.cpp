// Image files: round trips through every writer, every EXR channel layout the readers promise
// (written here with OpenEXR directly), the files the project reads from Debian packages and
// tests/data/golden, metadata, atomic writes and the errors.
#include "format/image/image.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "format/image/tonemap.h"
#include "format/io/atomic_file.h"
#include "tests/support/files.h"
#include "tests/support/scratch_test.h"

namespace trillium::image {
namespace {

namespace fs = std::filesystem;

class ImageFiles : public testing::ScratchTest {
 protected:
  ImageFiles() : ScratchTest("trillium_image_") {}
  // Files in dir_ other than the given one (leftover temporaries).
  int count_files() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
};

Image random_image(int w, int h, int c, float scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, scale);
  Image img(w, h, c);
  for (float& v : img.data) v = u(rng);
  return img;
}

// Writes a half-float EXR with the given channel names (values: channel k of pixel i = f(i, k)).
void write_half_exr(const fs::path& file, int w, int h, const std::vector<std::string>& names,
                    std::vector<half>& storage, Imath::Box2i window) {
  Imf::Header header(window, window);
  for (const auto& n : names) header.channels().insert(n, Imf::Channel(Imf::HALF));
  storage.resize(size_t(w) * h * names.size());
  for (size_t i = 0; i < storage.size(); ++i) storage[i] = half(float(i % 97) * 0.125f);
  Imf::FrameBuffer fb;
  for (size_t k = 0; k < names.size(); ++k) {
    fb.insert(names[k],
              Imf::Slice::Make(Imf::HALF, storage.data() + k, window, sizeof(half) * names.size(),
                               sizeof(half) * names.size() * w));
  }
  Imf::OutputFile out(file.c_str(), header);
  out.setFrameBuffer(fb);
  out.writePixels(h);
}

TEST_F(ImageFiles, ExrFloatRoundTripIsExact) {
  for (int c : {1, 3, 4}) {
    const Image img = random_image(37, 19, c, 100.0f, 7 + c);
    const fs::path f = dir_ / ("rt" + std::to_string(c) + ".exr");
    write_exr(f, img, {{"tonemap", "none"}, {"origin", "test"}});
    const Image back = read_image(f);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 19);
    EXPECT_EQ(back.channels, c);
    EXPECT_EQ(back.data, img.data);
    const Metadata meta = read_image_metadata(f);
    EXPECT_EQ(meta.at("origin"), "test");
    EXPECT_EQ(meta.at("tonemap"), "none");
  }
}

TEST_F(ImageFiles, ExrWritesAreDeterministic) {
  const Image img = random_image(64, 32, 3, 4.0f, 3);
  write_exr(dir_ / "a.exr", img);
  write_exr(dir_ / "b.exr", img);
  EXPECT_EQ(testing::slurp(dir_ / "a.exr"), testing::slurp(dir_ / "b.exr"));
}

TEST_F(ImageFiles, ExrHalfChannelsAndLayouts) {
  std::vector<half> s;
  const Imath::Box2i window({0, 0}, {9, 5});
  struct Case {
    std::vector<std::string> names;
    int channels;
    std::vector<int> source;  // file channel index per image channel (sorted by name in file)
  };
  // Channel index k in `names` holds storage[i * n + k].
  const std::vector<Case> cases = {
      {{"R", "G", "B"}, 3, {0, 1, 2}},
      {{"B", "G", "R", "A"}, 4, {2, 1, 0, 3}},
      {{"Y"}, 1, {0}},
      {{"Y", "A"}, 4, {0, 0, 0, 1}},
      {{"diffuse.R", "diffuse.G", "diffuse.B", "spec.R", "spec.G", "spec.B"}, 3, {0, 1, 2}},
      {{"Z"}, 1, {0}},
  };
  for (const Case& c : cases) {
    const fs::path f = dir_ / "half.exr";
    write_half_exr(f, 10, 6, c.names, s, window);
    const Image img = read_image(f);
    ASSERT_EQ(img.channels, c.channels) << c.names[0];
    for (int i = 0; i < 60; ++i) {
      for (int k = 0; k < c.channels; ++k) {
        EXPECT_EQ(img.data[size_t(i) * c.channels + k],
                  float(s[size_t(i) * c.names.size() + c.source[k]]))
            << c.names[0] << " pixel " << i << " channel " << k;
      }
    }
  }
}

TEST_F(ImageFiles, ExrDataWindowTiledAndLuminanceChroma) {
  // A data window away from the origin: the image is the data window.
  std::vector<half> s;
  write_half_exr(dir_ / "offset.exr", 4, 3, {"R", "G", "B"}, s, Imath::Box2i({5, 7}, {8, 9}));
  Image img = read_image(dir_ / "offset.exr");
  EXPECT_EQ(img.width, 4);
  EXPECT_EQ(img.height, 3);
  EXPECT_EQ(img.at(3, 2, 1), float(s[(2 * 4 + 3) * 3 + 1]));

  // Tiled, float.
  {
    Imf::Header header(20, 12);
    header.setTileDescription(Imf::TileDescription(8, 8, Imf::ONE_LEVEL));
    for (const char* n : {"R", "G", "B"}) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
    const Image src = random_image(20, 12, 3, 5.0f, 11);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c) {
      fb.insert(std::string(1, "RGB"[c]), Imf::Slice::Make(Imf::FLOAT, src.data.data() + c,
                                                           header.dataWindow(), 12, 12 * 20));
    }
    Imf::TiledOutputFile out((dir_ / "tiled.exr").c_str(), header);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  EXPECT_EQ(read_image(dir_ / "tiled.exr").data, random_image(20, 12, 3, 5.0f, 11).data);

  // Luminance-chroma (Y, RY, BY subsampled): decoded to RGB; a grey image stays grey.
  {
    const int w = 16, h = 8;
    std::vector<Imf::Rgba> px(w * h);
    for (int i = 0; i < w * h; ++i) px[i] = Imf::Rgba(0.25f, 0.25f, 0.25f, 1.0f);
    Imf::RgbaOutputFile out((dir_ / "yc.exr").c_str(), w, h, Imf::WRITE_YCA);
    out.setFrameBuffer(px.data(), 1, w);
    out.writePixels(h);
  }
  img = read_image(dir_ / "yc.exr");
  ASSERT_EQ(img.channels, 4);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(5, 3, c), 0.25f, 2e-3);
  EXPECT_EQ(img.at(5, 3, 3), 1.0f);
}

TEST_F(ImageFiles, ReadsTheEnvironmentsAndGoldenImagesTheProjectUses) {
  // blender-data's studio lights: float RGB, DWAB, 1024 x 512.
  const fs::path studio = "/usr/share/blender/datafiles/studiolights/world";
  for (const char* name : {"forest.exr", "city.exr", "sunset.exr"}) {
    const Image img = read_image(studio / name);
    EXPECT_EQ(img.width, 1024) << name;
    EXPECT_EQ(img.height, 512) << name;
    EXPECT_EQ(img.channels, 3) << name;
    // DWAB is lossy: these files hold a few hundred slightly negative values (down to -0.004),
    // which are read as they are (nothing is clamped on reading).
    double sum = 0;
    for (float v : img.data) {
      ASSERT_TRUE(std::isfinite(v));
      ASSERT_GT(v, -0.01f);
      sum += v;
    }
    EXPECT_GT(sum, 0.0) << name;
  }
  const fs::path golden = fs::path(TRILLIUM_SOURCE_DIR) / "tests/data/golden";
  const Image cycles = read_image(golden / "bunny-forest/cycles.exr");
  EXPECT_EQ(cycles.width, 256);
  EXPECT_EQ(cycles.channels, 4);  // RGBA, A = coverage
  const Image masks = read_image(golden / "sphere-sun/masks.exr");
  EXPECT_EQ(masks.channels, 3);
  const Image sky = read_image(golden / "sphere-sun/sun_sky.exr");
  EXPECT_EQ(sky.width, 2 * sky.height);
}

TEST_F(ImageFiles, PngRoundTripAndMetadata) {
  Image display(17, 5, 4);
  for (size_t i = 0; i < display.data.size(); ++i) display.data[i] = float(i % 256) / 255.0f;
  write_png(dir_ / "a.png", display, {{"tonemap", "pbr-neutral"}, {"Software", "trillium"}});
  const Image raw = read_image(dir_ / "a.png", /*srgb_to_linear=*/false);
  ASSERT_EQ(raw.channels, 4);
  for (size_t i = 0; i < raw.data.size(); ++i) EXPECT_FLOAT_EQ(raw.data[i], display.data[i]);
  const Image lin = read_image(dir_ / "a.png");
  for (size_t p = 0; p < lin.pixel_count(); ++p) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(lin.data[p * 4 + c], srgb_to_linear(display.data[p * 4 + c]), 1e-6);
    }
    EXPECT_FLOAT_EQ(lin.data[p * 4 + 3], display.data[p * 4 + 3]);  // alpha is linear
  }
  const Metadata meta = read_image_metadata(dir_ / "a.png");
  EXPECT_EQ(meta.at("tonemap"), "pbr-neutral");
  EXPECT_EQ(meta.at("Software"), "trillium");
  // Out-of-range values are clamped; NaN becomes 0.
  Image odd(3, 1, 1);
  odd.data = {-1.0f, 2.0f, std::nanf("")};
  write_png(dir_ / "odd.png", odd);
  const Image back = read_image(dir_ / "odd.png", false);
  EXPECT_EQ(back.channels, 1);
  EXPECT_EQ(back.data, (std::vector<float>{0.0f, 1.0f, 0.0f}));
}

// A 16-bit RGB PNG assembled by hand (zlib from the system), since stb writes only 8 bits.
void write_png16(const fs::path& file, int w, int h, const std::vector<uint16_t>& rgb) {
  auto be32 = [](std::string& s, uint32_t v) {
    for (int k = 24; k >= 0; k -= 8) s.push_back(char((v >> k) & 0xff));
  };
  auto chunk = [&](std::string& out, const std::string& type, const std::string& data) {
    be32(out, uint32_t(data.size()));
    const std::string body = type + data;
    out += body;
    be32(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
  };
  std::string ihdr;
  be32(ihdr, w);
  be32(ihdr, h);
  ihdr += std::string{16, 2, 0, 0, 0};  // 16 bits, truecolour, deflate, no filter, no interlace
  std::string raw;
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    for (int x = 0; x < w * 3; ++x) {
      const uint16_t v = rgb[size_t(y) * w * 3 + x];
      raw.push_back(char(v >> 8));
      raw.push_back(char(v & 0xff));
    }
  }
  uLongf len = compressBound(uLong(raw.size()));
  std::string z(len, '\0');
  ASSERT_EQ(compress(reinterpret_cast<Bytef*>(z.data()), &len,
                     reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size())),
            Z_OK);
  z.resize(len);
  std::string png = "\x89PNG\r\n\x1a\n";
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  std::ofstream(file, std::ios::binary) << png;
}

TEST_F(ImageFiles, Png16BitKeepsPrecision) {
  std::vector<uint16_t> rgb(5 * 3 * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint16_t(i * 1499 + 1);
  write_png16(dir_ / "deep.png", 5, 3, rgb);
  const Image img = read_image(dir_ / "deep.png", false);
  ASSERT_EQ(img.channels, 3);
  for (size_t i = 0; i < rgb.size(); ++i) EXPECT_FLOAT_EQ(img.data[i], rgb[i] / 65535.0f);
}

TEST_F(ImageFiles, RadianceHdrRoundTripWithinRgbePrecision) {
  Image img = random_image(31, 9, 3, 50.0f, 5);
  img.at(0, 0, 0) = 1e4f;  // a bright texel
  write_hdr(dir_ / "env.hdr", img);
  const Image back = read_image(dir_ / "env.hdr");
  ASSERT_EQ(back.channels, 3);
  ASSERT_EQ(back.width, 31);
  for (size_t p = 0; p < img.pixel_count(); ++p) {
    const float peak = std::max({img.data[p * 3], img.data[p * 3 + 1], img.data[p * 3 + 2]});
    // RGBE: a shared exponent and 8-bit mantissas, so errors are relative to the largest channel.
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(back.data[p * 3 + c], img.data[p * 3 + c], peak / 128.0f);
  }
}

TEST_F(ImageFiles, WriteImageDispatchesAndRecordsTheToneMapper) {
  Image lin(4, 4, 3);
  for (float& v : lin.data) v = 0.5f;
  write_image(dir_ / "p.png", lin, {{"tonemap", "aces"}});
  const Metadata meta = read_image_metadata(dir_ / "p.png");
  EXPECT_EQ(meta.at("tonemap"), "aces");
  EXPECT_EQ(meta.at("transfer"), "sRGB");
  const Image d = read_image(dir_ / "p.png", false);
  EXPECT_NEAR(
      d.data[0],
      std::round(linear_to_srgb(tone_map(glm::vec3(0.5f), ToneMapper::kAces).r) * 255) / 255, 1e-6);
  write_image(dir_ / "p.exr", lin);
  EXPECT_EQ(read_image(dir_ / "p.exr").data, lin.data);
  EXPECT_THROW(write_image(dir_ / "p.tga", lin), ImageError);
  EXPECT_THROW(write_image(dir_ / "q.png", lin, {{"tonemap", "reinhard"}}), ImageError);
}

TEST_F(ImageFiles, WritesAreAtomic) {
  const fs::path f = dir_ / "out.exr";
  write_exr(f, random_image(8, 8, 3, 1.0f, 1));
  const Image before = read_image(f);
  // An encoder failure (2 channels are not writable) leaves the old file and no temporary.
  Image bad(8, 8, 2);
  EXPECT_THROW(write_exr(f, bad), ImageError);
  EXPECT_THROW(write_png(dir_ / "out.exr", bad), ImageError);
  EXPECT_EQ(read_image(f).data, before.data);
  EXPECT_EQ(count_files(), 1);
  // A writer that throws half-way through leaves nothing behind.
  EXPECT_THROW(format::write_atomically(dir_ / "x.bin",
                                        [](const fs::path& tmp) {
                                          std::ofstream(tmp) << "partial";
                                          throw std::runtime_error("interrupted");
                                        }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "x.bin"));
  EXPECT_EQ(count_files(), 1);
  // Replacing works and a missing directory is an error naming the file.
  format::write_file_atomically(dir_ / "t.txt", "one");
  format::write_file_atomically(dir_ / "t.txt", "two");
  std::string s;
  std::ifstream(dir_ / "t.txt") >> s;
  EXPECT_EQ(s, "two");
  try {
    write_png(dir_ / "no/such/dir.png", Image(1, 1, 3));
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("no/such/dir.png"), std::string::npos) << e.what();
  }
}

TEST_F(ImageFiles, ErrorsNameTheFile) {
  auto message = [](const fs::path& f) {
    try {
      read_image(f);
    } catch (const ImageError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(dir_ / "missing.exr"), (dir_ / "missing.exr").string() + ": file not found");
  std::ofstream(dir_ / "junk.exr") << "not an exr";
  std::ofstream(dir_ / "junk.png") << "not a png";
  std::ofstream(dir_ / "junk.hdr") << "not a radiance file";
  std::ofstream(dir_ / "junk.bmp") << "BM";
  for (const char* name : {"junk.exr", "junk.png", "junk.hdr", "junk.bmp"}) {
    const std::string m = message(dir_ / name);
    EXPECT_EQ(m.rfind((dir_ / name).string() + ": ", 0), 0u) << m;
  }
  // A truncated EXR.
  write_exr(dir_ / "full.exr", random_image(64, 64, 3, 1.0f, 2));
  std::ifstream in(dir_ / "full.exr", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir_ / "cut.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_NE(message(dir_ / "cut.exr").find("cut.exr: "), std::string::npos);
  // Only string attributes are metadata, and reserved EXR names are refused.
  EXPECT_THROW(write_exr(dir_ / "r.exr", Image(2, 2, 3), {{"channels", "x"}}), ImageError);
}

}  // namespace
}  // namespace trillium::image
