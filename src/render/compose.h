#pragma once
// Compose: a scene at time t (or one stage, still) becomes a DrawList. Points are interpolated
// between stages keeping their identity, projected by the panel's camera and sorted back to front.
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "anim/timeline.h"
#include "render/camera.h"
#include "render/chart.h"
#include "render/drawlist.h"
#include "render/move.h"
#include "render/outlines.h"
#include "render/stage_points.h"

namespace warpreel {

/// All that a panel's picture takes from the clock at one instant, and nothing more: the
/// stages and the move between them, the keyframes' clock only while stage b has a key ahead or
/// behind it (clamped to its first and last keys), the orbit only when a stage shown is 3D, a
/// chart's clock only for a chart. Two instants with equal
/// PanelTimes in every panel are the same picture (a hold draws one frame many times).
struct PanelTime {
  TimelineState state;
  double orbit = 0;    ///< seconds of orbit (OrbitTime)
  double chart_t = 0;  ///< seconds, for a chart panel
  friend bool operator==(const PanelTime&, const PanelTime&) = default;
};

/// What a stage's points are drawn with whatever the clock says, a function of the stage and its
/// parameters alone: the samples embedded in the world, and with an integrand each one's radius
/// factor (the square root of its weight f/pdf over the mean weight) and the Monte Carlo estimate
/// of the integral.
struct StagePoints {
  std::vector<Vec3> world;
  std::vector<float> radii;  ///< empty without an integrand
  double mean = 0, variance = 0;
  /// RollTargetOf each world position, for a stage the points roll and press into (else empty)
  std::vector<RollTarget> roll_targets;
  /// log2 of each point's RelativeDensities, for a view coloured by density (else empty)
  std::vector<double> log_densities;
};

class Composer {
 public:
  /// The cache must outlive the composer; frames are composed concurrently from many threads.
  Composer(const StageCache& cache, int width, int height);
  double duration() const { return duration_; }
  /// The frame at t seconds: frame(t) == draw(times(t)).
  DrawList frame(double t) const;
  /// Each panel's PanelTime at t seconds. Cheap: a frame whose times equal the previous frame's
  /// is that frame again, without composing either.
  std::vector<PanelTime> times(double t) const;
  /// The frame for the panels' times.
  DrawList draw(const std::vector<PanelTime>& times) const;
  /// Stage k of panel p on its own, at the end of its hold (keyframes at their last value).
  DrawList still(int panel, int stage) const;

 private:
  struct PanelView {
    Timeline timeline;
    std::vector<double> orbit_time;  ///< seconds spent in 3D stages, sampled every kOrbitStep
  };
  struct Layout {
    Vec2 centre;
    double width, height;
    double title_y, label_y;
  };
  /// A stage without keyframes shows the same points in every frame, and a view with grid lines
  /// the same grid held on it and moving into it from a stage without keyframes: worked out once.
  struct FixedPoints {
    std::once_flag once, hold_grid_once, move_grid_once;
    StagePoints points;
    WarpedGrid hold_grid, move_grid;
  };
  /// Stage k of panel p with these parameters (its fixed ones, unless it is keyframed); with
  /// roll_targets only when the points are moving into it.
  const StagePoints& PointsOf(int p, int k, const WarpParams& params, bool moving_in) const;
  Layout PanelLayout(int p) const;
  Camera StageCamera(const Stage& stage, const View& view, const Layout& layout,
                     double orbit_t) const;
  double OrbitTime(int p, double t) const;
  PanelTime PanelTimeOf(int p, const TimelineState& state, double t) const;
  void DrawPanel(int p, const PanelTime& time, DrawList& list) const;

  const StageCache* cache_;
  int width_, height_;
  double duration_;
  std::vector<PanelView> panels_;
  std::vector<ChartData> charts_;          ///< per panel; empty runs for stage panels
  std::vector<Rgba> colors_;               ///< each point's colour, by id
  std::vector<std::uint8_t> highlighted_;  ///< by id, 1 for the scene's highlighted points
  std::vector<std::vector<std::unique_ptr<FixedPoints>>> fixed_;  ///< per panel and stage
  std::uint64_t serial_;  ///< this composer among all, for the per-thread keyframed points
};

/// Blends two cameras by s (elevation, azimuth, target and zoom alike).
Camera Blend(const Camera& a, const Camera& b, double s);

}  // namespace warpreel
