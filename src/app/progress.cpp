#include "app/progress.h"

#include <cstdio>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

namespace warpreel {

Progress::Progress(bool enabled, int total)
    : enabled_(enabled), total_(total), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

bool ProgressWanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO); }

void Progress::Advance() {
  ++done_;
  auto now = std::chrono::steady_clock::now();
  if (enabled_ && (now - last_draw_ > std::chrono::milliseconds(100) || done_ == total_)) {
    last_draw_ = now;
    Draw();
  }
}

void Progress::Draw() {
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  double fps = elapsed > 0 ? done_ / elapsed : 0;
  double left = fps > 0 ? (total_ - done_) / fps : 0;
  constexpr int kWidth = 30;
  int filled = total_ > 0 ? done_ * kWidth / total_ : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  int secs = static_cast<int>(left + 0.5);
  fmt::print(stderr, "\r[{}] {}/{} frames  {:.1f} fps  {}:{:02d} left ", bar, done_, total_, fps, secs / 60, secs % 60);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (enabled_) fmt::print(stderr, "\r{:79}\r", "");
}

}  // namespace warpreel
