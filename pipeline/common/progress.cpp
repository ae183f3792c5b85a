#include "pipeline/common/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace trillium::pipeline {
namespace {

std::atomic<Progress::Mode> g_default{Progress::Mode::kAuto};

}  // namespace

void Progress::set_default_mode(Mode m) {
  g_default.store(m);
}

Progress::Mode Progress::mode_from_flags(bool quiet, bool progress) {
  return quiet ? Mode::kNever : progress ? Mode::kAlways : Mode::kAuto;
}

Progress::Progress(std::string label, uint64_t total, Mode mode)
    : label_(std::move(label)), total_(total == 0 ? 1 : total) {
  if (mode == Mode::kAuto) mode = g_default.load();
  enabled_ = mode == Mode::kAlways || (mode == Mode::kAuto && isatty(STDERR_FILENO));
  start_ = last_draw_ = std::chrono::steady_clock::now();
}

Progress::~Progress() {
  finish();
}

double Progress::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(uint64_t n) {
  done_.fetch_add(n, std::memory_order_relaxed);
  redraw_if_due();
}

void Progress::advance_to(double fraction) {
  const uint64_t target =
      std::min(total_, static_cast<uint64_t>(std::clamp(fraction, 0.0, 1.0) * double(total_)));
  uint64_t done = done_.load(std::memory_order_relaxed);
  while (done < target && !done_.compare_exchange_weak(done, target, std::memory_order_relaxed)) {
  }
  redraw_if_due();
}

void Progress::redraw_if_due() {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // Cheap check before taking the lock: redraw at most ten times a second, and not during the
  // first second (short steps stay quiet).
  if (now - last_draw_ < std::chrono::milliseconds(100) || now - start_ < std::chrono::seconds(1))
    return;
  std::lock_guard lock(mutex_);
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void Progress::finish() {
  if (!enabled_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (drawn_) draw(true);
}

void Progress::draw(bool final) {
  const uint64_t done = std::min(done_.load(), total_);
  const double f = double(done) / double(total_);
  const double t = elapsed_seconds();
  constexpr int kWidth = 30;
  char bar[kWidth + 1];
  const int filled = static_cast<int>(f * kWidth);
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = 0;
  if (final) {
    std::fprintf(stderr, "\r%s [%s] 100%% %.1f s\n", label_.c_str(), bar, t);
  } else {
    const double eta = f > 0 ? t * (1 - f) / f : 0;
    std::fprintf(stderr, "\r%s [%s] %3d%% %.1f s, ETA %.0f s ", label_.c_str(), bar, int(f * 100),
                 t, eta);
  }
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace trillium::pipeline
