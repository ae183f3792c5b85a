#include "runtime/gl/gpu_timer.h"

#include <algorithm>

#include "runtime/gl/error.h"

namespace trillium::gl {

GpuTimer::GpuTimer(int depth) : queries_(static_cast<size_t>(std::max(depth, 1))) {
  glCreateQueries(GL_TIME_ELAPSED, static_cast<GLsizei>(queries_.size()), queries_.data());
  check("GpuTimer");
  // One bracket per query around a real (1 x 1) clear, read back at once. Mesa's llvmpipe
  // answers the first GL_TIME_ELAPSED query of a context that runs rasterizer work with the
  // time since boot (3,944,732 ms for a 900 ms frame), so the first real measurement must not
  // be that one.
  GLuint tex = 0, fbo = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &tex);
  glTextureStorage2D(tex, 1, GL_RGBA8, 1, 1);
  glCreateFramebuffers(1, &fbo);
  glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, tex, 0);
  const GLfloat zero[4] = {0, 0, 0, 0};
  for (const GLuint q : queries_) {
    glBeginQuery(GL_TIME_ELAPSED, q);
    glClearNamedFramebufferfv(fbo, GL_COLOR, 0, zero);
    glEndQuery(GL_TIME_ELAPSED);
  }
  for (const GLuint q : queries_) {
    GLuint64 ns = 0;
    glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
  }
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(1, &tex);
  check("GpuTimer warm-up");
}

GpuTimer::~GpuTimer() {
  glDeleteQueries(static_cast<GLsizei>(queries_.size()), queries_.data());
}

void GpuTimer::begin() {
  if (open_) throw GlError("GpuTimer::begin: the previous bracket is still open");
  // Reusing a query whose result was never read drops that result.
  auto it = std::find(pending_.begin(), pending_.end(), next_);
  if (it != pending_.end()) {
    pending_.erase(it);
    ++dropped_;
  }
  glBeginQuery(GL_TIME_ELAPSED, queries_[static_cast<size_t>(next_)]);
  check("GpuTimer::begin");
  open_ = true;
}

void GpuTimer::end() {
  if (!open_) throw GlError("GpuTimer::end without begin");
  glEndQuery(GL_TIME_ELAPSED);
  check("GpuTimer::end");
  pending_.push_back(next_);
  next_ = (next_ + 1) % static_cast<int>(queries_.size());
  open_ = false;
}

std::optional<double> GpuTimer::poll() {
  if (pending_.empty()) return std::nullopt;
  const GLuint q = queries_[static_cast<size_t>(pending_.front())];
  GLint available = 0;
  glGetQueryObjectiv(q, GL_QUERY_RESULT_AVAILABLE, &available);
  if (!available) {
    check("GpuTimer::poll");
    return std::nullopt;
  }
  GLuint64 ns = 0;
  glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
  check("GpuTimer::poll");
  pending_.pop_front();
  return static_cast<double>(ns) * 1e-6;
}

std::optional<double> GpuTimer::wait() {
  if (pending_.empty()) return std::nullopt;
  const GLuint q = queries_[static_cast<size_t>(pending_.front())];
  GLuint64 ns = 0;
  glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);  // blocks until available
  check("GpuTimer::wait");
  pending_.pop_front();
  return static_cast<double>(ns) * 1e-6;
}

}  // namespace trillium::gl
