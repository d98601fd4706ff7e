#pragma once
// A progress bar on stderr (frames done, fps, time left), drawn only when stderr is a terminal.
#include <chrono>

namespace warpreel {

class Progress {
 public:
  Progress(bool enabled, int total);
  void Advance();
  /// Clears the bar.
  void Finish();

 private:
  void Draw();
  bool enabled_;
  int total_, done_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

/// True when progress should be drawn: not --quiet and stderr is a terminal.
bool ProgressWanted(bool quiet);

}  // namespace warpreel
