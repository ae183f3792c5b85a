#include "runtime/gl/upload_ring.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace trillium::gl {
namespace {

size_t align_up(size_t v, size_t a) {
  return (v + a - 1) / a * a;
}

size_t components(GLenum format) {
  switch (format) {
    case GL_RED:
    case GL_RED_INTEGER:
    case GL_DEPTH_COMPONENT:
      return 1;
    case GL_RG:
    case GL_RG_INTEGER:
      return 2;
    case GL_RGB:
    case GL_RGB_INTEGER:
    case GL_BGR:
      return 3;
    case GL_RGBA:
    case GL_RGBA_INTEGER:
    case GL_BGRA:
      return 4;
    default:
      throw GlError("UploadRing: unsupported pixel format " + std::to_string(format));
  }
}

size_t type_bytes(GLenum type) {
  switch (type) {
    case GL_UNSIGNED_BYTE:
    case GL_BYTE:
      return 1;
    case GL_UNSIGNED_SHORT:
    case GL_SHORT:
    case GL_HALF_FLOAT:
      return 2;
    case GL_UNSIGNED_INT:
    case GL_INT:
    case GL_FLOAT:
      return 4;
    default:
      throw GlError("UploadRing: unsupported pixel type " + std::to_string(type));
  }
}

}  // namespace

UploadRing::UploadRing(size_t capacity_bytes)
    : capacity_(align_up(std::max(capacity_bytes, 4 * kAlignment), kAlignment)) {
  const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  ring_ = Buffer(capacity_, flags, nullptr, "upload ring");
  mapped_ = static_cast<std::byte*>(
      glMapNamedBufferRange(ring_.id(), 0, static_cast<GLsizeiptr>(capacity_), flags));
  check("UploadRing: persistent map");
  if (!mapped_) throw GlError("UploadRing: glMapNamedBufferRange returned null");
  worker_ = std::thread([this] { worker_loop(); });
}

UploadRing::~UploadRing() {
  try {
    finish();
  } catch (...) {
    // A destructor cannot report; the failed uploads were already dropped by pump().
  }
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  work_cv_.notify_all();
  worker_.join();
  glUnmapNamedBuffer(ring_.id());
}

void UploadRing::worker_loop() {
  for (;;) {
    Job* job = nullptr;
    {
      std::unique_lock lock(mutex_);
      work_cv_.wait(lock, [&] { return stop_ || !work_.empty(); });
      if (work_.empty()) return;  // stop_
      job = work_.front();
      work_.pop_front();
      in_progress_ = job;
    }
    try {
      if (job->bytes > 0) {
        (*job->writer)(std::span<std::byte>(mapped_ + job->ring_offset, job->bytes),
                       job->writer_offset);
      }
    } catch (...) {
      job->error = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      job->written.store(true, std::memory_order_release);
      in_progress_ = nullptr;
    }
    written_cv_.notify_all();
  }
}

bool UploadRing::reserve(size_t bytes, size_t* offset, size_t* reserved) {
  const size_t size = align_up(std::max<size_t>(bytes, 1), kAlignment);
  if (size > capacity_) return false;
  if (used_ == 0) head_ = tail_ = 0;
  if (used_ > 0 && head_ == tail_) return false;  // full
  if (head_ >= tail_) {
    if (size <= capacity_ - head_) {
      *offset = head_;
      *reserved = size;
      head_ += size;
      used_ += size;
      return true;
    }
    if (size <= tail_) {  // wrap: the end of the ring is padding held by this reservation
      *offset = 0;
      *reserved = (capacity_ - head_) + size;
      used_ += *reserved;
      head_ = size;
      return true;
    }
    return false;
  }
  if (size <= tail_ - head_) {
    *offset = head_;
    *reserved = size;
    head_ += size;
    used_ += size;
    return true;
  }
  return false;
}

size_t UploadRing::bytes_in_flight() const {
  return used_;
}

void UploadRing::enqueue(std::unique_ptr<Job> job) {
  Job* raw = job.get();
  pending_.push_back(std::move(job));
  {
    std::lock_guard lock(mutex_);
    work_.push_back(raw);
  }
  work_cv_.notify_one();
}

void UploadRing::retire_signalled(bool block_for_oldest) {
  while (!batches_.empty()) {
    Batch& b = batches_.front();
    if (!b.fence.signalled()) {
      if (!block_for_oldest) break;
      while (!b.fence.wait(100'000'000)) {
      }
    }
    tail_ = b.ring_end;
    used_ -= b.bytes;
    if (used_ == 0) head_ = tail_ = 0;
    batches_.pop_front();
    block_for_oldest = false;
  }
}

bool UploadRing::wait_for_room() {
  const size_t before = used_;
  pump();
  if (used_ < before) return true;  // the pump retired a batch
  if (!batches_.empty()) {
    retire_signalled(true);
    return true;
  }
  if (!pending_.empty()) {
    Job* front = pending_.front().get();
    std::unique_lock lock(mutex_);
    written_cv_.wait(lock, [&] { return front->written.load(std::memory_order_acquire); });
    return true;
  }
  return false;
}

UploadTicket UploadRing::pump() {
  size_t batch_end = 0, batch_bytes = 0;
  bool any = false;
  auto close_batch = [&](Fence fence) {
    batches_.push_back(Batch{std::move(fence), batch_end, batch_bytes});
    ++stats_.fences;
    any = false;
    batch_bytes = 0;
  };
  while (!pending_.empty() && pending_.front()->written.load(std::memory_order_acquire)) {
    Job& job = *pending_.front();
    if (job.error) {
      // Drop this job and every later one: stop the worker from starting them, wait for the
      // one it may be writing, release their space (no GPU copy reads it, so no fence) and
      // rethrow. Dropped uploads count as issued so that later tickets keep their order.
      if (any) {
        close_batch(Fence::insert());
        glFlush();
      }
      {
        std::unique_lock lock(mutex_);
        work_.clear();
        written_cv_.wait(lock, [&] { return in_progress_ == nullptr; });
      }
      size_t end = 0, bytes = 0;
      for (const auto& p : pending_) {
        if (p->reserved == 0) continue;
        end = p->ring_end;
        bytes += p->reserved;
      }
      const std::exception_ptr error = job.error;
      issued_through_ = pending_.back()->ticket;
      pending_.clear();
      if (bytes > 0) batches_.push_back(Batch{Fence{}, end, bytes});
      retire_signalled(false);
      std::rethrow_exception(error);
    }
    if (job.bytes > 0) {
      if (job.dst_texture) {
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, ring_.id());
        glTextureSubImage2D(job.dst_texture, job.level, job.x, job.y, job.w, job.h, job.format,
                            job.type, reinterpret_cast<const void*>(job.ring_offset));
        glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
      } else {
        glCopyNamedBufferSubData(ring_.id(), job.dst_buffer, static_cast<GLintptr>(job.ring_offset),
                                 static_cast<GLintptr>(job.dst_offset),
                                 static_cast<GLsizeiptr>(job.bytes));
      }
      ++stats_.chunks;
      stats_.bytes += job.bytes;
    }
    if (job.reserved > 0) {
      batch_end = job.ring_end;
      batch_bytes += job.reserved;
      any = true;
    }
    if (job.last_chunk) issued_through_ = job.ticket;
    pending_.pop_front();
  }
  if (any) {
    close_batch(Fence::insert());
    glFlush();  // a fence that never reaches the GPU never signals
  }
  check("UploadRing::pump");
  retire_signalled(false);
  return issued_through_;
}

UploadTicket UploadRing::upload_buffer(const Buffer& dst, size_t dst_offset, size_t bytes,
                                       Writer writer) {
  if (dst_offset > dst.size() || bytes > dst.size() - dst_offset) {
    throw GlError("UploadRing::upload_buffer: range [" + std::to_string(dst_offset) + ", " +
                  std::to_string(dst_offset + bytes) + ") outside the destination's " +
                  std::to_string(dst.size()) + " bytes");
  }
  const UploadTicket ticket = next_ticket_++;
  ++stats_.uploads;
  auto shared = std::make_shared<Writer>(std::move(writer));
  const size_t chunk = chunk_limit();
  size_t done = 0;
  bool stalled = false;
  do {
    const size_t n = std::min(chunk, bytes - done);
    auto job = std::make_unique<Job>();
    job->ticket = ticket;
    job->bytes = n;
    job->writer_offset = done;
    job->writer = shared;
    job->dst_buffer = dst.id();
    job->dst_offset = dst_offset + done;
    if (n > 0) {
      while (!reserve(n, &job->ring_offset, &job->reserved)) {
        stalled = true;
        if (!wait_for_room()) throw GlError("UploadRing: no room for a chunk (internal error)");
      }
      job->ring_end = job->ring_offset + align_up(n, kAlignment);
    }
    done += n;
    job->last_chunk = done == bytes;
    enqueue(std::move(job));
  } while (done < bytes);
  if (stalled) ++stats_.stalls;
  return ticket;
}

UploadTicket UploadRing::upload_buffer(const Buffer& dst, size_t dst_offset,
                                       std::vector<std::byte> data) {
  auto owned = std::make_shared<std::vector<std::byte>>(std::move(data));
  const size_t bytes = owned->size();
  return upload_buffer(dst, dst_offset, bytes, [owned](std::span<std::byte> out, size_t offset) {
    std::memcpy(out.data(), owned->data() + offset, out.size());
  });
}

std::optional<UploadTicket> UploadRing::try_upload_buffer(const Buffer& dst, size_t dst_offset,
                                                          size_t bytes, Writer writer) {
  // Room for the whole upload now (after retiring what has signalled), or nothing is queued.
  pump();
  const size_t chunk = chunk_limit();
  size_t needed = 0;
  for (size_t done = 0; done < bytes; done += chunk) {
    needed += align_up(std::min(chunk, bytes - done), kAlignment);
  }
  // Conservative: the free bytes must hold the upload even if it has to wrap once.
  if (needed > 0 && capacity_ - used_ < needed + chunk) return std::nullopt;
  return upload_buffer(dst, dst_offset, bytes, std::move(writer));
}

UploadTicket UploadRing::upload_texture(const Texture2D& dst, int level, int x, int y, int w, int h,
                                        GLenum format, GLenum type, size_t row_bytes,
                                        Writer writer) {
  if (level < 0 || level >= dst.levels() || x < 0 || y < 0 || w <= 0 || h <= 0 ||
      x + w > dst.width(level) || y + h > dst.height(level)) {
    throw GlError("UploadRing::upload_texture: region " + std::to_string(w) + " x " +
                  std::to_string(h) + " at (" + std::to_string(x) + ", " + std::to_string(y) +
                  ") outside level " + std::to_string(level) + " of the texture");
  }
  const size_t pixel = components(format) * type_bytes(type);
  if (row_bytes != pixel * static_cast<size_t>(w)) {
    throw GlError("UploadRing::upload_texture: row_bytes " + std::to_string(row_bytes) + " but " +
                  std::to_string(w) + " pixels of this format/type take " +
                  std::to_string(pixel * static_cast<size_t>(w)));
  }
  if (row_bytes > chunk_limit()) {
    throw GlError("UploadRing::upload_texture: a row of " + std::to_string(row_bytes) +
                  " bytes exceeds the ring's chunk size " + std::to_string(chunk_limit()));
  }
  const UploadTicket ticket = next_ticket_++;
  ++stats_.uploads;
  auto shared = std::make_shared<Writer>(std::move(writer));
  const int rows_per_chunk = static_cast<int>(std::max<size_t>(1, chunk_limit() / row_bytes));
  bool stalled = false;
  for (int row = 0; row < h; row += rows_per_chunk) {
    const int rows = std::min(rows_per_chunk, h - row);
    auto job = std::make_unique<Job>();
    job->ticket = ticket;
    job->bytes = row_bytes * static_cast<size_t>(rows);
    job->writer_offset = static_cast<size_t>(row);
    job->writer = shared;
    job->dst_texture = dst.id();
    job->level = level;
    job->x = x;
    job->y = y + row;
    job->w = w;
    job->h = rows;
    job->format = format;
    job->type = type;
    while (!reserve(job->bytes, &job->ring_offset, &job->reserved)) {
      stalled = true;
      if (!wait_for_room()) throw GlError("UploadRing: no room for a chunk (internal error)");
    }
    job->ring_end = job->ring_offset + align_up(job->bytes, kAlignment);
    job->last_chunk = row + rows == h;
    enqueue(std::move(job));
  }
  if (stalled) ++stats_.stalls;
  return ticket;
}

void UploadRing::finish() {
  while (!pending_.empty()) {
    Job* front = pending_.front().get();
    {
      std::unique_lock lock(mutex_);
      written_cv_.wait(lock, [&] { return front->written.load(std::memory_order_acquire); });
    }
    pump();
  }
  while (!batches_.empty()) retire_signalled(true);
}

}  // namespace trillium::gl
