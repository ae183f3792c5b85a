// GPU time of a span of GL commands (GL_TIME_ELAPSED queries), read back without blocking.
//
// A GpuTimer owns a small ring of query objects so that frame N's time can be read a few frames
// later, when the GPU has finished it: begin()/end() bracket the commands (one bracket open at a
// time, and GL_TIME_ELAPSED brackets of different timers must not overlap, a GL rule); poll()
// returns the oldest finished measurement, if any, without waiting. If more brackets are
// started than the ring holds before they are polled, the oldest results are dropped (counted
// in dropped()). wait() blocks for the oldest one (for tests and one-shot measurements).
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "runtime/gl/gl.h"

namespace trillium::gl {

class GpuTimer {
 public:
  explicit GpuTimer(int depth = 4);
  ~GpuTimer();
  GpuTimer(const GpuTimer&) = delete;
  GpuTimer& operator=(const GpuTimer&) = delete;

  void begin();
  void end();
  // Oldest finished measurement in milliseconds, or nullopt if none is ready.
  std::optional<double> poll();
  // Oldest measurement, waiting for the GPU; nullopt if none is outstanding.
  std::optional<double> wait();
  int outstanding() const { return static_cast<int>(pending_.size()); }
  uint64_t dropped() const { return dropped_; }

 private:
  std::vector<GLuint> queries_;
  std::deque<int> pending_;  // indices into queries_, oldest first
  int next_ = 0;
  bool open_ = false;
  uint64_t dropped_ = 0;
};

}  // namespace trillium::gl
