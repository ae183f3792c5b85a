#include "runtime/gl/readback.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace trillium::gl {
namespace {

GLenum format_of(int channels) {
  switch (channels) {
    case 1:
      return GL_RED;
    case 3:
      return GL_RGB;
    case 4:
      return GL_RGBA;
    default:
      throw GlError("readback: channels must be 1, 3 or 4, not " + std::to_string(channels));
  }
}

image::Image flipped(const std::vector<float>& rows_bottom_up, int w, int h, int c) {
  image::Image img(w, h, c);
  const size_t row = size_t(w) * size_t(c);
  for (int y = 0; y < h; ++y) {
    std::memcpy(img.data.data() + size_t(y) * row, rows_bottom_up.data() + size_t(h - 1 - y) * row,
                row * sizeof(float));
  }
  return img;
}

}  // namespace

image::Image read_framebuffer(GLuint framebuffer, int width, int height, int channels) {
  const GLenum format = format_of(channels);
  std::vector<float> data(size_t(width) * size_t(height) * size_t(channels));
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  glReadBuffer(framebuffer == 0 ? GL_BACK : GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT);
  glReadnPixels(0, 0, width, height, format, GL_FLOAT,
                static_cast<GLsizei>(data.size() * sizeof(float)), data.data());
  check("read_framebuffer(" + std::to_string(width) + " x " + std::to_string(height) + ")");
  return flipped(data, width, height, channels);
}

image::Image read_framebuffer(const Framebuffer& fb, int channels) {
  return read_framebuffer(fb.id(), fb.width(), fb.height(), channels);
}

image::Image read_texture(const Texture2D& texture, int level, int channels) {
  const int w = texture.width(level), h = texture.height(level);
  std::vector<float> data(size_t(w) * size_t(h) * size_t(channels));
  texture.read(level, format_of(channels), GL_FLOAT, data.data(), data.size() * sizeof(float));
  return flipped(data, w, h, channels);
}

}  // namespace trillium::gl
