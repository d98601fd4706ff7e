#pragma once
// Time in a panel: which stages are on screen and how far the move between them has got.
#include <vector>

#include "scene/scene.h"

namespace warpreel {

/// Eases s in [0, 1].
double Ease(Easing easing, double s);

/// What a panel shows at one instant: stage a moving to stage b by eased s (a == b while holding).
struct TimelineState {
  int a = 0, b = 0;
  double s = 0;        ///< eased progress of the move, 0 while holding
  double local_t = 0;  ///< seconds since stage b's span began (its keyframes' clock)
  friend bool operator==(const TimelineState&, const TimelineState&) = default;
};

class Timeline {
 public:
  explicit Timeline(const Panel& panel);
  /// Seconds the panel lasts: the first stage's hold, then each later stage's transition + hold.
  double duration() const { return starts_.empty() ? 0 : ends_.back(); }
  /// Seconds at which stage k's span (transition, then hold) begins.
  double start(int k) const { return starts_[k]; }
  TimelineState at(double t) const;

 private:
  const Panel* panel_;
  std::vector<double> starts_, ends_;
};

/// The value of a keyframed track at local time t: held before the first and after the last key.
double TrackValue(const ParamTrack& track, double t);

/// The stage's parameters at local time t, with every track applied.
WarpParams ParamsAt(const Stage& stage, double t);

/// How long stage k of a list is on screen: its move in (none for the first) and its hold.
double StageSpan(const std::vector<Stage>& stages, int k);

/// The parameters of stage k's still (`warpreel stage`, the serve page): the end of its hold,
/// keyframes at their last value.
WarpParams StillParams(const std::vector<Stage>& stages, int k);

/// The whole scene's length: its longest panel (shorter ones hold their last stage).
double SceneDuration(const Scene& scene);

/// Frames for a duration at fps: round(duration * fps), at least 1.
int FrameCount(double duration, int fps);

}  // namespace warpreel
