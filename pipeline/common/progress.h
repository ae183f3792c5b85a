// A progress bar for steps that run longer than a second: "label [#####.....] 45% 12.3 s, ETA 15 s"
// on stderr. It draws only when stderr is a terminal (or when forced, for logs), at most 10 times a
// second, and is thread-safe: workers call advance() from any thread. Shared by every pipeline
// tool (bake, light, generate, reference), so their bars look alike in a terminal and in logs.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace trillium::pipeline {

class Progress {
 public:
  enum class Mode { kAuto, kAlways, kNever };  // kAuto: only on a terminal

  Progress(std::string label, uint64_t total, Mode mode = Mode::kAuto);
  ~Progress();  // finishes the line if anything was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(uint64_t n = 1);
  // For steps that report the fraction done: moves the count up to that fraction of the total
  // (clamped to [0, 1]; never back).
  void advance_to(double fraction);
  void finish();
  double elapsed_seconds() const;

  // Global default for tools' -q / --progress flags.
  static void set_default_mode(Mode m);
  // The mode a tool's -q and --progress flags ask for (-q wins).
  static Mode mode_from_flags(bool quiet, bool progress);

 private:
  void redraw_if_due();
  void draw(bool final);

  std::string label_;
  uint64_t total_;
  std::atomic<uint64_t> done_{0};
  bool enabled_;
  bool drawn_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace trillium::pipeline
