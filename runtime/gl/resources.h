// Owning handles for GL objects with immutable storage (OpenGL 4.5 direct state access).
//
//   Buffer       glNamedBufferStorage: size fixed at creation; flags say whether the CPU may
//                write it later (GL_DYNAMIC_STORAGE_BIT for write(), GL_MAP_* for mapping).
//                Shaders read it as an SSBO (bind_storage) or UBO (bind_uniform).
//   Texture2D    glTextureStorage2D: format and mip count fixed; levels filled by upload() or
//                through UploadRing (upload_ring.h); bytes() is its GPU memory.
//   Framebuffer  an offscreen target: one colour texture (RGBA32F by default) and a 24-bit
//                depth renderbuffer; readback.h reads it into an image::Image.
//
// Handles are move-only and must be destroyed while their context is current. Every method
// calls check() (error.h), so a GL error throws at the call that caused it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "runtime/gl/error.h"
#include "runtime/gl/gl.h"

namespace trillium::gl {

class Buffer {
 public:
  Buffer() = default;
  // bytes > 0; data (if not null) initialises the whole buffer.
  Buffer(size_t bytes, GLbitfield flags, const void* data = nullptr, std::string label = "");
  template <class T>
  static Buffer from(std::span<const T> data, GLbitfield flags = 0, std::string label = "") {
    return Buffer(data.size_bytes() > 0 ? data.size_bytes() : 4, flags,
                  data.empty() ? nullptr : data.data(), std::move(label));
  }
  ~Buffer();
  Buffer(Buffer&& o) noexcept;
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  GLuint id() const { return id_; }
  size_t size() const { return size_; }
  GLbitfield flags() const { return flags_; }
  explicit operator bool() const { return id_ != 0; }

  void bind_storage(GLuint binding) const;  // GL_SHADER_STORAGE_BUFFER, whole buffer
  void bind_storage(GLuint binding, size_t offset, size_t bytes) const;
  void bind_uniform(GLuint binding) const;
  // glNamedBufferSubData (needs GL_DYNAMIC_STORAGE_BIT); throws on a range outside the buffer.
  void write(size_t offset, const void* data, size_t bytes) const;
  template <class T>
  void write(size_t offset, std::span<const T> data) const {
    write(offset, data.data(), data.size_bytes());
  }
  // glGetNamedBufferSubData: synchronous, waits for the GPU.
  void read(size_t offset, void* data, size_t bytes) const;
  template <class T>
  std::vector<T> read_all() const {
    std::vector<T> out(size_ / sizeof(T));
    read(0, out.data(), out.size() * sizeof(T));
    return out;
  }

 private:
  void check_range(size_t offset, size_t bytes, const char* what) const;
  GLuint id_ = 0;
  size_t size_ = 0;
  GLbitfield flags_ = 0;
};

// Bytes per texel of a sized internal format (the common colour and depth formats); throws for
// others.
size_t texel_bytes(GLenum internal_format);

class Texture2D {
 public:
  Texture2D() = default;
  // levels = 0 means the full mip chain down to 1 x 1.
  Texture2D(int width, int height, GLenum internal_format, int levels = 1, std::string label = "");
  ~Texture2D();
  Texture2D(Texture2D&& o) noexcept;
  Texture2D& operator=(Texture2D&& o) noexcept;
  Texture2D(const Texture2D&) = delete;
  Texture2D& operator=(const Texture2D&) = delete;

  GLuint id() const { return id_; }
  int width(int level = 0) const;
  int height(int level = 0) const;
  int levels() const { return levels_; }
  GLenum internal_format() const { return format_; }
  // GPU memory of all levels (texel bytes x texels; drivers may pad).
  size_t bytes() const;

  // Nearest filtering and clamp-to-edge: shaders that filter do it themselves with texelFetch.
  void set_nearest_clamp() const;
  void bind(GLuint unit) const;
  // Tightly packed rows (GL_UNPACK_ALIGNMENT 1) of `format`/`type` for one level region.
  void upload(int level, int x, int y, int w, int h, GLenum format, GLenum type,
              const void* data) const;
  // Whole level, tightly packed, as `format`/`type`.
  void read(int level, GLenum format, GLenum type, void* data, size_t bytes) const;

 private:
  GLuint id_ = 0;
  int width_ = 0, height_ = 0, levels_ = 0;
  GLenum format_ = 0;
};

class Framebuffer {
 public:
  Framebuffer() = default;
  Framebuffer(int width, int height, GLenum color_format = GL_RGBA32F, bool depth = true);
  ~Framebuffer();
  Framebuffer(Framebuffer&& o) noexcept;
  Framebuffer& operator=(Framebuffer&& o) noexcept;
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  GLuint id() const { return fbo_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Texture2D& color() const { return color_; }
  // Binds as the draw and read framebuffer and sets the viewport to the whole target.
  void bind() const;

 private:
  GLuint fbo_ = 0, depth_ = 0;
  int width_ = 0, height_ = 0;
  Texture2D color_;
};

// A GL fence: signalled once every command issued before it has completed on the GPU.
class Fence {
 public:
  Fence() = default;
  static Fence insert();
  ~Fence();
  Fence(Fence&& o) noexcept;
  Fence& operator=(Fence&& o) noexcept;
  Fence(const Fence&) = delete;
  Fence& operator=(const Fence&) = delete;

  explicit operator bool() const { return sync_ != nullptr; }
  // Non-blocking.
  bool signalled() const;
  // Blocks up to timeout_ns (flushing first); true when signalled.
  bool wait(uint64_t timeout_ns) const;

 private:
  GLsync sync_ = nullptr;
};

}  // namespace trillium::gl
