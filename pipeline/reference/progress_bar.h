// A one-line progress bar on stderr ("reference [#####     ]  52%  3.1 s"), redrawn in place
// with a carriage return, at most every 1% or 0.2 s. Only draws when enabled (the caller
// decides: a terminal, or asked for); update() may be called from any thread.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace trillium::reference {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();  // finishes the line if anything was drawn
  void update(double fraction);
  void finish();

  // Whether stderr is a terminal.
  static bool stderr_is_terminal();

 private:
  void draw(double fraction);

  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace trillium::reference
