// Reading rendered pixels back into trillium::image::Image (format/image/image.h).
//
// GL's rows go bottom-up; Image's row 0 is the top of the picture (as stored on disk), so rows
// are flipped: Image pixel (x, y) is framebuffer pixel (x, height - 1 - y). Values are read as
// float (linear; nothing is clamped or tone-mapped). channels: 1 (R), 3 (RGB) or 4 (RGBA).
#pragma once

#include "format/image/image.h"
#include "runtime/gl/resources.h"

namespace trillium::gl {

// The colour attachment 0 of `framebuffer` (0: the default framebuffer of a window).
image::Image read_framebuffer(GLuint framebuffer, int width, int height, int channels = 3);
image::Image read_framebuffer(const Framebuffer& framebuffer, int channels = 3);
// One level of a texture, with the same row flip (texture row 0 is the bottom row for GL).
image::Image read_texture(const Texture2D& texture, int level = 0, int channels = 3);

}  // namespace trillium::gl
