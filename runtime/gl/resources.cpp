#include "runtime/gl/resources.h"

#include <algorithm>
#include <string>
#include <utility>

namespace trillium::gl {
namespace {

void label(GLenum kind, GLuint id, const std::string& text) {
  if (!text.empty()) glObjectLabel(kind, id, static_cast<GLsizei>(text.size()), text.data());
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Buffer

Buffer::Buffer(size_t bytes, GLbitfield flags, const void* data, std::string name)
    : size_(bytes), flags_(flags) {
  if (bytes == 0) throw GlError("Buffer " + name + ": size 0 (immutable storage needs > 0 bytes)");
  glCreateBuffers(1, &id_);
  glNamedBufferStorage(id_, static_cast<GLsizeiptr>(bytes), data, flags);
  label(GL_BUFFER, id_, name);
  check("Buffer(" + std::to_string(bytes) + " bytes" + (name.empty() ? "" : ", " + name) + ")");
}

Buffer::~Buffer() {
  if (id_) glDeleteBuffers(1, &id_);
}

Buffer::Buffer(Buffer&& o) noexcept
    : id_(std::exchange(o.id_, 0)), size_(std::exchange(o.size_, 0)), flags_(o.flags_) {}

Buffer& Buffer::operator=(Buffer&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteBuffers(1, &id_);
    id_ = std::exchange(o.id_, 0);
    size_ = std::exchange(o.size_, 0);
    flags_ = o.flags_;
  }
  return *this;
}

void Buffer::check_range(size_t offset, size_t bytes, const char* what) const {
  if (offset > size_ || bytes > size_ - offset) {
    throw GlError(std::string(what) + ": range [" + std::to_string(offset) + ", " +
                  std::to_string(offset + bytes) + ") outside the buffer's " +
                  std::to_string(size_) + " bytes");
  }
}

void Buffer::bind_storage(GLuint binding) const {
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, binding, id_);
  check("Buffer::bind_storage");
}

void Buffer::bind_storage(GLuint binding, size_t offset, size_t bytes) const {
  check_range(offset, bytes, "Buffer::bind_storage");
  glBindBufferRange(GL_SHADER_STORAGE_BUFFER, binding, id_, static_cast<GLintptr>(offset),
                    static_cast<GLsizeiptr>(bytes));
  check("Buffer::bind_storage(range)");
}

void Buffer::bind_uniform(GLuint binding) const {
  glBindBufferBase(GL_UNIFORM_BUFFER, binding, id_);
  check("Buffer::bind_uniform");
}

void Buffer::write(size_t offset, const void* data, size_t bytes) const {
  check_range(offset, bytes, "Buffer::write");
  if (!(flags_ & GL_DYNAMIC_STORAGE_BIT)) {
    throw GlError("Buffer::write: buffer was created without GL_DYNAMIC_STORAGE_BIT");
  }
  if (bytes == 0) return;
  glNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
  check("Buffer::write");
}

void Buffer::read(size_t offset, void* data, size_t bytes) const {
  check_range(offset, bytes, "Buffer::read");
  if (bytes == 0) return;
  // Shader writes through SSBOs need a barrier before the read is ordered after them.
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  glGetNamedBufferSubData(id_, static_cast<GLintptr>(offset), static_cast<GLsizeiptr>(bytes), data);
  check("Buffer::read");
}

// ---------------------------------------------------------------------------------------------
// Texture2D

size_t texel_bytes(GLenum f) {
  switch (f) {
    case GL_R8:
      return 1;
    case GL_RG8:
    case GL_R16F:
      return 2;
    case GL_RGB8:
    case GL_SRGB8:
      return 3;
    case GL_RGBA8:
    case GL_SRGB8_ALPHA8:
    case GL_R32F:
    case GL_R32UI:
    case GL_RG16F:
    case GL_RGB10_A2:
    case GL_R11F_G11F_B10F:
    case GL_DEPTH_COMPONENT24:
    case GL_DEPTH_COMPONENT32F:
    case GL_DEPTH24_STENCIL8:
      return 4;
    case GL_RGB16F:
      return 6;
    case GL_RGBA16F:
    case GL_RG32F:
    case GL_RG32UI:
      return 8;
    case GL_RGB32F:
      return 12;
    case GL_RGBA32F:
    case GL_RGBA32UI:
      return 16;
    default:
      throw GlError("texel_bytes: unsupported internal format " + std::to_string(f));
  }
}

Texture2D::Texture2D(int width, int height, GLenum internal_format, int levels, std::string name)
    : width_(width), height_(height), format_(internal_format) {
  if (width <= 0 || height <= 0) {
    throw GlError("Texture2D: size " + std::to_string(width) + " x " + std::to_string(height));
  }
  int full = 1;
  while ((std::max(width, height) >> full) > 0) ++full;
  levels_ = levels <= 0 ? full : std::min(levels, full);
  texel_bytes(internal_format);  // rejects formats bytes() cannot account for
  glCreateTextures(GL_TEXTURE_2D, 1, &id_);
  glTextureStorage2D(id_, levels_, internal_format, width, height);
  glTextureParameteri(id_, GL_TEXTURE_BASE_LEVEL, 0);
  glTextureParameteri(id_, GL_TEXTURE_MAX_LEVEL, levels_ - 1);
  label(GL_TEXTURE, id_, name);
  check("Texture2D(" + std::to_string(width) + " x " + std::to_string(height) + ", " +
        std::to_string(levels_) + " levels" + (name.empty() ? "" : ", " + name) + ")");
}

Texture2D::~Texture2D() {
  if (id_) glDeleteTextures(1, &id_);
}

Texture2D::Texture2D(Texture2D&& o) noexcept
    : id_(std::exchange(o.id_, 0)),
      width_(o.width_),
      height_(o.height_),
      levels_(o.levels_),
      format_(o.format_) {}

Texture2D& Texture2D::operator=(Texture2D&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteTextures(1, &id_);
    id_ = std::exchange(o.id_, 0);
    width_ = o.width_;
    height_ = o.height_;
    levels_ = o.levels_;
    format_ = o.format_;
  }
  return *this;
}

int Texture2D::width(int level) const {
  return std::max(1, width_ >> level);
}
int Texture2D::height(int level) const {
  return std::max(1, height_ >> level);
}

size_t Texture2D::bytes() const {
  if (!id_) return 0;
  size_t total = 0;
  for (int l = 0; l < levels_; ++l) total += size_t(width(l)) * size_t(height(l));
  return total * texel_bytes(format_);
}

void Texture2D::set_nearest_clamp() const {
  glTextureParameteri(id_, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
  glTextureParameteri(id_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  check("Texture2D::set_nearest_clamp");
}

void Texture2D::bind(GLuint unit) const {
  glBindTextureUnit(unit, id_);
  check("Texture2D::bind");
}

void Texture2D::upload(int level, int x, int y, int w, int h, GLenum format, GLenum type,
                       const void* data) const {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  glTextureSubImage2D(id_, level, x, y, w, h, format, type, data);
  check("Texture2D::upload(level " + std::to_string(level) + ")");
}

void Texture2D::read(int level, GLenum format, GLenum type, void* data, size_t bytes) const {
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT);
  glGetTextureImage(id_, level, format, type, static_cast<GLsizei>(bytes), data);
  check("Texture2D::read(level " + std::to_string(level) + ")");
}

// ---------------------------------------------------------------------------------------------
// Framebuffer

Framebuffer::Framebuffer(int width, int height, GLenum color_format, bool depth)
    : width_(width), height_(height), color_(width, height, color_format, 1, "framebuffer colour") {
  color_.set_nearest_clamp();
  glCreateFramebuffers(1, &fbo_);
  glNamedFramebufferTexture(fbo_, GL_COLOR_ATTACHMENT0, color_.id(), 0);
  if (depth) {
    glCreateRenderbuffers(1, &depth_);
    glNamedRenderbufferStorage(depth_, GL_DEPTH_COMPONENT24, width, height);
    glNamedFramebufferRenderbuffer(fbo_, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  }
  const GLenum status = glCheckNamedFramebufferStatus(fbo_, GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError("Framebuffer(" + std::to_string(width) + " x " + std::to_string(height) +
                  "): incomplete, status " + std::to_string(status));
  }
  check("Framebuffer");
}

Framebuffer::~Framebuffer() {
  if (fbo_) glDeleteFramebuffers(1, &fbo_);
  if (depth_) glDeleteRenderbuffers(1, &depth_);
}

Framebuffer::Framebuffer(Framebuffer&& o) noexcept
    : fbo_(std::exchange(o.fbo_, 0)),
      depth_(std::exchange(o.depth_, 0)),
      width_(o.width_),
      height_(o.height_),
      color_(std::move(o.color_)) {}

Framebuffer& Framebuffer::operator=(Framebuffer&& o) noexcept {
  if (this != &o) {
    if (fbo_) glDeleteFramebuffers(1, &fbo_);
    if (depth_) glDeleteRenderbuffers(1, &depth_);
    fbo_ = std::exchange(o.fbo_, 0);
    depth_ = std::exchange(o.depth_, 0);
    width_ = o.width_;
    height_ = o.height_;
    color_ = std::move(o.color_);
  }
  return *this;
}

void Framebuffer::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glViewport(0, 0, width_, height_);
  check("Framebuffer::bind");
}

// ---------------------------------------------------------------------------------------------
// Fence

Fence Fence::insert() {
  Fence f;
  f.sync_ = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  check("glFenceSync");
  return f;
}

Fence::~Fence() {
  if (sync_) glDeleteSync(sync_);
}

Fence::Fence(Fence&& o) noexcept : sync_(std::exchange(o.sync_, nullptr)) {}

Fence& Fence::operator=(Fence&& o) noexcept {
  if (this != &o) {
    if (sync_) glDeleteSync(sync_);
    sync_ = std::exchange(o.sync_, nullptr);
  }
  return *this;
}

bool Fence::signalled() const {
  if (!sync_) return true;
  GLint status = GL_UNSIGNALED;
  glGetSynciv(sync_, GL_SYNC_STATUS, 1, nullptr, &status);
  return status == GL_SIGNALED;
}

bool Fence::wait(uint64_t timeout_ns) const {
  if (!sync_) return true;
  const GLenum r = glClientWaitSync(sync_, GL_SYNC_FLUSH_COMMANDS_BIT, timeout_ns);
  if (r == GL_WAIT_FAILED) check("glClientWaitSync");
  return r == GL_ALREADY_SIGNALED || r == GL_CONDITION_SATISFIED;
}

}  // namespace trillium::gl
