// Asynchronous streaming uploads through a persistently mapped ring buffer.
//
// The renderer streams coefficient bands coarse to fine while it draws: decoding and copying
// bytes must not stall the GL thread, and the GL thread must never wait for the GPU to let the
// CPU write. The ring does this with three parties:
//
//   GL thread   upload_*() reserves ring space (FIFO, 256-byte aligned) and queues a job;
//               pump() (once a frame) issues the GL copy of every job the worker has finished,
//               in order (glCopyNamedBufferSubData into a buffer, or glTextureSubImage2D from
//               the ring bound as GL_PIXEL_UNPACK_BUFFER), then one fence for the batch, and
//               recycles the space of batches whose fence has signalled.
//   worker      one thread that runs each job's Writer into the mapped ring memory (decode,
//               convert or memcpy: whatever produces the bytes), in queue order.
//   GPU         executes the copies; the fence tells the ring when the space is free again.
//
// The ring is one buffer of glBufferStorage(GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT |
// GL_MAP_COHERENT_BIT), mapped once for its lifetime. Coherent mapping makes the worker's writes
// visible to every GL command issued after them; the worker publishes "written" with release
// order and pump() reads it with acquire order, so a copy is only issued after its bytes are in.
//
// Contract:
//   - upload_*() and pump() run on the thread where the context is current; Writers run on the
//     worker and must not call GL. A Writer fills exactly the span it is given; for uploads
//     larger than one chunk (capacity / 4) it is called once per chunk with the chunk's offset
//     in the upload (buffers) or first row (textures), in order.
//   - An upload is *issued* once pump() has submitted all its copies: every GL command issued
//     afterwards (a draw, a dispatch) sees the data. issued(t) and issued_through() say so
//     without blocking. finish() waits until everything queued is issued and the GPU is done.
//   - upload_*() blocks (pumping, and waiting for the worker or the oldest fence) only when the
//     ring has no room; try_upload_buffer() returns std::nullopt instead.
//   - An exception thrown by a Writer is rethrown by the pump() (or finish()) that reaches its
//     job; that job and every job queued after it are dropped (their destinations keep their
//     old bytes, except chunks of the same upload issued before the failing one), and their
//     tickets count as issued so that later tickets stay ordered.
//   - Destinations must outlive the issue of their uploads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "runtime/gl/resources.h"

namespace trillium::gl {

using UploadTicket = uint64_t;  // 1, 2, 3, ... in the order of upload_*() calls

struct UploadStats {
  uint64_t uploads = 0;  // upload_*() calls
  uint64_t chunks = 0;   // GL copies issued
  uint64_t bytes = 0;    // bytes issued
  uint64_t stalls = 0;   // upload_*() calls that had to wait for room
  uint64_t fences = 0;   // batches fenced
};

class UploadRing {
 public:
  // Writer(span to fill, offset in the upload in bytes (buffers) or first row (textures)).
  using Writer = std::function<void(std::span<std::byte> out, size_t offset)>;

  static constexpr size_t kAlignment = 256;

  explicit UploadRing(size_t capacity_bytes = size_t{64} << 20);
  ~UploadRing();  // finish(), then joins the worker
  UploadRing(const UploadRing&) = delete;
  UploadRing& operator=(const UploadRing&) = delete;

  // `bytes` bytes into dst at dst_offset, produced by `writer`.
  UploadTicket upload_buffer(const Buffer& dst, size_t dst_offset, size_t bytes, Writer writer);
  // Copies `data` (kept alive by the ring until written).
  UploadTicket upload_buffer(const Buffer& dst, size_t dst_offset, std::vector<std::byte> data);
  // As upload_buffer, or nullopt (nothing queued) when the ring has no room right now.
  std::optional<UploadTicket> try_upload_buffer(const Buffer& dst, size_t dst_offset, size_t bytes,
                                                Writer writer);
  // Rows [y, y + h) of a level region, tightly packed rows of `row_bytes` each, in GL's
  // format/type (e.g. GL_RGB, GL_HALF_FLOAT). The Writer gets whole rows.
  UploadTicket upload_texture(const Texture2D& dst, int level, int x, int y, int w, int h,
                              GLenum format, GLenum type, size_t row_bytes, Writer writer);

  // Issues finished jobs, fences them, recycles retired space. Returns issued_through().
  UploadTicket pump();
  // All tickets <= the result have been issued.
  UploadTicket issued_through() const { return issued_through_; }
  bool issued(UploadTicket t) const { return t <= issued_through_; }
  // Blocks until every queued upload is issued and the GPU has executed the copies.
  void finish();

  size_t capacity() const { return capacity_; }
  // Bytes reserved by jobs not yet retired.
  size_t bytes_in_flight() const;
  const UploadStats& stats() const { return stats_; }

 private:
  struct Job {
    UploadTicket ticket = 0;
    bool last_chunk = false;  // the ticket is issued once its last chunk is
    size_t ring_offset = 0, ring_end = 0, bytes = 0;
    size_t reserved = 0;       // ring bytes held, alignment and wrap padding included
    size_t writer_offset = 0;  // passed to the writer
    std::shared_ptr<Writer> writer;
    // Destination: a buffer, or a texture region.
    GLuint dst_buffer = 0;
    size_t dst_offset = 0;
    GLuint dst_texture = 0;
    int level = 0, x = 0, y = 0, w = 0, h = 0;
    GLenum format = 0, type = 0;
    std::atomic<bool> written{false};
    std::exception_ptr error;
  };
  struct Batch {
    Fence fence;
    size_t ring_end = 0;  // space up to here (in ring order) is free once the fence signals
    size_t bytes = 0;
  };

  // Reserves `bytes` in the ring, or returns false. *offset gets the aligned start.
  // *reserved gets the ring bytes it holds (alignment and wrap padding included).
  bool reserve(size_t bytes, size_t* offset, size_t* reserved);
  void enqueue(std::unique_ptr<Job> job);
  // Makes room: pumps, then waits for the worker or the oldest fence. False if nothing can
  // free space (then the request is larger than the ring).
  bool wait_for_room();
  void retire_signalled(bool block_for_oldest);
  void worker_loop();
  size_t chunk_limit() const { return capacity_ / 4 / kAlignment * kAlignment; }

  size_t capacity_;
  Buffer ring_;
  std::byte* mapped_ = nullptr;

  // Ring space: [tail_, head_) in ring order is reserved (possibly wrapping). used_ counts
  // reserved bytes including alignment and wrap padding.
  size_t head_ = 0, tail_ = 0, used_ = 0;

  UploadTicket next_ticket_ = 1;
  UploadTicket issued_through_ = 0;
  std::deque<std::unique_ptr<Job>> pending_;  // queued or being written, in order (GL thread)
  std::deque<Batch> batches_;                 // issued, fence not yet seen signalled
  UploadStats stats_;

  // Worker queue (raw pointers into pending_; the GL thread owns the jobs).
  std::mutex mutex_;
  std::condition_variable work_cv_, written_cv_;
  std::deque<Job*> work_;
  Job* in_progress_ = nullptr;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace trillium::gl
