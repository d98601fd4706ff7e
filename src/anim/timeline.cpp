#include "anim/timeline.h"

#include <algorithm>
#include <cmath>

namespace warpreel {

double Ease(Easing easing, double s) {
  s = std::clamp(s, 0.0, 1.0);
  switch (easing) {
    case Easing::Linear: return s;
    case Easing::Cubic: return s < 0.5 ? 4 * s * s * s : 1 - 4 * std::pow(1 - s, 3);
    case Easing::Smooth: return s * s * s * (s * (6 * s - 15) + 10);  // Perlin's smootherstep
  }
  return s;
}

double StageSpan(const std::vector<Stage>& stages, int k) {
  return (k == 0 ? 0.0 : stages[k].transition) + stages[k].hold;
}

WarpParams StillParams(const std::vector<Stage>& stages, int k) { return ParamsAt(stages[k], StageSpan(stages, k)); }

Timeline::Timeline(const Panel& panel) : panel_(&panel) {
  double t = 0;
  for (std::size_t k = 0; k < panel.stages.size(); ++k) {
    starts_.push_back(t);
    t += StageSpan(panel.stages, static_cast<int>(k));
    ends_.push_back(t);
  }
}

TimelineState Timeline::at(double t) const {
  int n = static_cast<int>(starts_.size());
  int k = 0;
  while (k + 1 < n && t >= starts_[k + 1]) ++k;
  TimelineState state;
  state.b = k;
  state.local_t = std::max(0.0, t - starts_[k]);
  double transition = k == 0 ? 0.0 : panel_->stages[k].transition;
  if (k > 0 && transition > 0 && state.local_t < transition) {
    state.a = k - 1;
    state.s = Ease(Easing::Smooth, state.local_t / transition);
  } else {
    state.a = k;
    state.s = 0;
  }
  return state;
}

double TrackValue(const ParamTrack& track, double t) {
  const auto& keys = track.keys;
  if (t <= keys.front().t) return keys.front().value;
  if (t >= keys.back().t) return keys.back().value;
  auto next = std::upper_bound(keys.begin(), keys.end(), t, [](double x, const Keyframe& k) { return x < k.t; });
  auto prev = next - 1;
  double s = Ease(track.easing, (t - prev->t) / (next->t - prev->t));
  return prev->value + (next->value - prev->value) * s;
}

WarpParams ParamsAt(const Stage& stage, double t) {
  WarpParams params = stage.params;
  for (const ParamTrack& track : stage.tracks) *params.Scalar(track.name) = TrackValue(track, t);
  return params;
}

double SceneDuration(const Scene& scene) {
  double d = 0;
  for (const Panel& panel : scene.panels)
    d = std::max(d, panel.chart ? panel.chart->step * static_cast<double>(panel.chart->sample_counts.size())
                                : Timeline(panel).duration());
  return d;
}

int FrameCount(double duration, int fps) {
  return std::max(1, static_cast<int>(std::lround(duration * fps)));
}

}  // namespace warpreel
