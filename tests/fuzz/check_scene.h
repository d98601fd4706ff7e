#pragma once
// What a scene that loaded must satisfy, for the fuzz targets: the invariants the renderer relies
// on. A violation aborts, which libFuzzer reports as a crash with the input that caused it.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "anim/timeline.h"
#include "math/pointsets.h"
#include "scene/scene.h"

namespace warpreel::fuzz {

[[noreturn]] inline void Broken(const char* what) {
  std::fprintf(stderr, "scene invariant broken: %s\n", what);
  std::abort();
}

inline void CheckScene(const Scene& scene) {
  if (scene.panels.empty()) Broken("no panels");
  if (scene.count < 1) Broken("count < 1");
  double duration = SceneDuration(scene);
  if (!std::isfinite(duration) || duration < 0) Broken("duration not finite");
  for (const Panel& panel : scene.panels) {
    if (panel.chart) continue;
    if (panel.stages.empty()) Broken("a stage panel without stages");
    Timeline timeline(panel);
    for (double t : {0.0, duration / 3, duration, duration + 1}) {
      TimelineState s = timeline.at(t);
      if (s.a < 0 || s.b < 0 || s.b >= static_cast<int>(panel.stages.size()) ||
          !(s.s >= 0 && s.s <= 1))
        Broken("timeline state out of range");
    }
    for (const Stage& stage : panel.stages) {
      if (!stage.warp) Broken("a stage without a warp");
      for (const ParamTrack& track : stage.tracks)
        for (double t : {0.0, 0.5, 1e9})
          if (!std::isfinite(TrackValue(track, t))) Broken("keyframed value not finite");
    }
  }
  // Push a few points through every stage: the warps must accept every parameter that validated
  PointSet points =
      scene.pattern == Pattern::Explicit
          ? ExplicitPoints(scene.explicit_u, scene.dimension)
          : GeneratePoints(scene.pattern, std::min(scene.count, 16), scene.dimension, scene.seed);
  for (const Panel& panel : scene.panels)
    for (const Stage& stage : panel.stages)
      for (int i = 0; i < std::min(points.size(), 16); ++i) {
        Vec3 x = stage.warp->sample(std::span<const double>(points.point(i), 4), stage.params);
        if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
          Broken("a warp gave a non-finite sample");
      }
}

}  // namespace warpreel::fuzz
