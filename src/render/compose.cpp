#include "render/compose.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cstdint>
#include <limits>
#include <numeric>
#include <type_traits>
#include <utility>
#include <variant>

#include <fmt/format.h>

#include "math/per_thread.h"
#include "render/colormap.h"
#include "render/depth_order.h"
#include "render/labels.h"
#include "render/move.h"
#include "render/outlines.h"

namespace warpreel {
namespace {

constexpr double kOrbitStep = 1.0 / 240;  // fine enough that the orbit is smooth at any fps
constexpr Rgba kText{0.93f, 0.94f, 0.96f, 1.0f};

double Lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

// The parameters stage k shows at local time t; stage a of a move shows its final values.
WarpParams StageParams(const Stage& stage, double t) {
  return stage.tracks.empty() ? stage.params : ParamsAt(stage, t);
}

// The world positions of the samples x of a stage with params, and with an integrand each one's
// Monte Carlo weight f/pdf as a radius factor sqrt(weight / mean weight), so dot areas are
// proportional to f/pdf, and the estimate: the mean of f/pdf and the sample variance of one term
// (the estimator's variance is that over N).
void PreparePoints(const Stage& stage, const WarpParams& params, const std::vector<Vec3>& x,
                   StagePoints& out) {
  const Embedding embed(stage, params);
  out.world.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out.world[i] = embed(x[i]);
  out.radii.clear();
  out.mean = out.variance = 0;
  if (!stage.integrand) return;
  std::vector<double>& weight = PerThread<std::vector<double>, struct WeightScratch>();
  weight.resize(x.size());
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    double pdf = stage.warp->pdf(x[i], params);
    weight[i] = pdf > 0 ? stage.integrand->f(x[i]) / pdf : 0.0;
    sum += weight[i];
    sum2 += weight[i] * weight[i];
  }
  double mean = sum > 0 ? sum / static_cast<double>(x.size()) : 1.0;
  for (double w : weight)
    out.radii.push_back(static_cast<float>(std::clamp(std::sqrt(w / mean), 0.15, 2.5)));
  if (x.empty()) return;
  double n = static_cast<double>(x.size());
  out.mean = sum / n;
  out.variance = x.size() > 1 ? std::max(0.0, (sum2 - sum * sum / n) / (n - 1)) : 0.0;
}

// The points' RollTargets, for a stage they roll and press into
void PrepareRollTargets(const Stage& stage, StagePoints& points) {
  points.roll_targets.clear();
  if (stage.move != Move::RollPress) return;
  for (const Vec3& w : points.world) points.roll_targets.push_back(RollTargetOf(w));
}

// The log2 of the points' densities, for a view coloured by density
void PrepareLogDensities(const std::vector<double>& densities, StagePoints& points) {
  points.log_densities.clear();
  for (double d : densities) points.log_densities.push_back(std::log2(d));
}

// True when the parameters are the same bits (a keyframed stage's memo must not take -0 for +0)
bool SameBits(const WarpParams& a, const WarpParams& b) {
  for (int i = 0; i < WarpParams::kMaxScalars; ++i)
    if (std::bit_cast<std::uint64_t>(a.scalar(i)) != std::bit_cast<std::uint64_t>(b.scalar(i)))
      return false;
  for (int i = 0; i < WarpParams::kMaxVectors; ++i)
    for (int c = 0; c < 3; ++c)
      if (std::bit_cast<std::uint64_t>(a.vector(i)[c]) !=
          std::bit_cast<std::uint64_t>(b.vector(i)[c]))
        return false;
  return true;
}

/// Whether panel's title is drawn above it: beside other panels whenever it has one; a lone
/// panel's only when it is its own, not the scene's title that the panel of a scene's top-level
/// stages carries (drawn once, at the top).
bool DrawsPanelTitle(const Scene& scene, const Panel& panel) {
  return !panel.title.empty() && (scene.panels.size() > 1 || panel.title != scene.title);
}

/// The colour scale of ColorOfDensity, upright, centred on (x, y): density relative to uniform.
void DrawDensityBar(double x, double y, float px, DrawList& list) {
  const int steps = 32;
  const float w = 18 * px, h = 300 * px;
  const float top = static_cast<float>(y) - h / 2, left = static_cast<float>(x);
  for (int i = 0; i < steps; ++i) {
    double t = (i + 0.5) / steps;  // 0 at the bottom
    double relative = std::exp2((2 * t - 1) * kDensityLog2Range);
    float y1 = top + h * static_cast<float>(1 - double(i) / steps);
    float y0 = top + h * static_cast<float>(1 - double(i + 1) / steps);
    list.items.emplace_back(Rect{{left, y0}, {left + w, y1 + 0.5f}, ColorOfDensity(relative)});
  }
  for (auto [label, t] :
       {std::pair{"4x", 1.0}, {"2x", 0.75}, {"1x", 0.5}, {"1/2", 0.25}, {"1/4", 0.0}})
    list.items.emplace_back(
        Text{Vec2f(left + w + 8 * px, top + h * static_cast<float>(1 - t) + 8 * px), label,
             kSmallText * px, kText, TextAnchor::Left, false});
  list.items.emplace_back(Text{Vec2f(left + w / 2, top - 16 * px), "density", kSmallText * px,
                               kText, TextAnchor::Center, false});
}

}  // namespace

Camera Blend(const Camera& a, const Camera& b, double s) {
  Camera c = b;
  c.elevation_deg = Lerp(a.elevation_deg, b.elevation_deg, s);
  c.azimuth_deg = Lerp(a.azimuth_deg, b.azimuth_deg, s);
  c.target = a.target + (b.target - a.target) * s;
  c.pixels_per_unit = Lerp(a.pixels_per_unit, b.pixels_per_unit, s);
  return c;
}

Composer::Composer(const StageCache& cache, int width, int height)
    : cache_(&cache), width_(width), height_(height), duration_(SceneDuration(cache.scene())) {
  const Scene& scene = cache.scene();
  // A point's colour depends on its u alone: computed once, not per dot per frame (an OKLab
  // conversion with a cube, a pow and a sincos each)
  const PointSet& points = cache.points();
  colors_.reserve(points.size());
  for (int i = 0; i < points.size(); ++i)
    colors_.push_back(ColorOfUniforms(points.point(i)[0], points.point(i)[1]));
  // (a flag per point, not a binary search of the ids per dot per frame: its branches are
  // taken at random)
  highlighted_.assign(points.size(), 0);
  for (const int id : scene.highlight.ids)
    if (id >= 0 && id < points.size()) highlighted_[id] = 1;
  charts_ = PrepareCharts(scene);
  static std::atomic<std::uint64_t> composers{0};
  serial_ = ++composers;
  for (const Panel& panel : scene.panels) {
    fixed_.emplace_back();
    for (std::size_t k = 0; k < panel.stages.size(); ++k)
      fixed_.back().push_back(std::make_unique<FixedPoints>());
  }
  for (const Panel& panel : scene.panels) {
    PanelView view{Timeline(panel), {0.0}};
    if (panel.chart) {
      panels_.push_back(std::move(view));
      continue;
    }
    // The orbit advances only while 3D stages are on screen, so planar stages stay square-on
    int steps = static_cast<int>(std::ceil(duration_ / kOrbitStep)) + 1;
    double spent = 0;
    for (int i = 1; i <= steps; ++i) {
      TimelineState st = view.timeline.at((i - 0.5) * kOrbitStep);
      double w = Lerp(IsSpatial(panel.stages[st.a].warp->domain()),
                      IsSpatial(panel.stages[st.b].warp->domain()), st.s);
      spent += w * kOrbitStep;
      view.orbit_time.push_back(spent);
    }
    panels_.push_back(std::move(view));
  }
}

double Composer::OrbitTime(int p, double t) const {
  const auto& table = panels_[p].orbit_time;
  double x = std::clamp(t / kOrbitStep, 0.0, static_cast<double>(table.size() - 1));
  auto i = static_cast<std::size_t>(x);
  if (i + 1 >= table.size()) return table.back();
  return Lerp(table[i], table[i + 1], x - static_cast<double>(i));
}

Composer::Layout Composer::PanelLayout(int p) const {
  const Scene& scene = cache_->scene();
  int n = static_cast<int>(scene.panels.size());
  double top = scene.title.empty() ? 0.03 * height_ : 0.10 * height_;
  // A band for panel titles: always beside other panels, for a lone one when its title is drawn
  if (n > 1 || (n == 1 && DrawsPanelTitle(scene, scene.panels[0]))) top += 0.06 * height_;
  double bottom = 0.12 * height_;
  double w = static_cast<double>(width_) / n;
  Layout layout;
  layout.width = w;
  layout.height = height_ - top - bottom;
  layout.centre = {w * (p + 0.5), top + layout.height / 2};
  layout.title_y = top - 0.025 * height_;
  layout.label_y = height_ - 0.045 * height_;
  return layout;
}

Camera Composer::StageCamera(const Stage& stage, const View& view, const Layout& layout,
                             double orbit_t) const {
  Camera camera;
  camera.centre = layout.centre;
  camera.pixels_per_unit = view.scale * std::min(layout.width * 0.92, layout.height) / 2.5;
  Domain d = stage.warp->domain();
  if (IsSpatial(d)) {
    camera.elevation_deg = view.elevation_deg;
    camera.azimuth_deg = view.azimuth_deg + view.orbit_deg_per_s * orbit_t;
    // A hemisphere's dome rises above its rim; centre the whole of it
    if (d == Domain::Hemisphere) camera.target = {0, 0, 0.42};
    camera.pixels_per_unit *= d == Domain::Hemisphere ? 1.2 : 1.0;
  }
  return camera;
}

PanelTime Composer::PanelTimeOf(int p, const TimelineState& state, double t) const {
  const Panel& panel = cache_->scene().panels[p];
  PanelTime time;
  if (panel.chart) {
    time.chart_t = t;
    return time;
  }
  const Stage& a = panel.stages[state.a];
  const Stage& b = panel.stages[state.b];
  time.state = state;
  // DrawPanel reads the keyframes' clock only for stage b's parameters (a moving stage a shows
  // its final ones), where every track holds before its first key and after its last; and the
  // orbit only through StageCamera, which ignores it for planar stages
  if (b.tracks.empty()) {
    time.state.local_t = 0;
  } else {
    double first_key = b.tracks[0].keys.front().t, last_key = b.tracks[0].keys.back().t;
    for (const ParamTrack& track : b.tracks) {
      first_key = std::min(first_key, track.keys.front().t);
      last_key = std::max(last_key, track.keys.back().t);
    }
    time.state.local_t = std::clamp(state.local_t, first_key, last_key);
  }
  if (IsSpatial(a.warp->domain()) || IsSpatial(b.warp->domain())) time.orbit = OrbitTime(p, t);
  return time;
}

const StagePoints& Composer::PointsOf(int p, int k, const WarpParams& params,
                                      bool moving_in) const {
  const Scene& scene = cache_->scene();
  const Stage& stage = scene.panels[p].stages[k];
  const bool by_density = (scene.panels[p].view ? *scene.panels[p].view : scene.view).color_density;
  if (stage.tracks.empty()) {
    FixedPoints& fixed = *fixed_[p][k];
    std::call_once(fixed.once, [&] {
      PreparePoints(stage, params, cache_->samples(p, k), fixed.points);
      PrepareRollTargets(stage, fixed.points);
      if (by_density) PrepareLogDensities(cache_->densities(p, k), fixed.points);
    });
    return fixed.points;
  }
  // A keyframed stage, for the parameters this thread drew it with last: frames go on showing the
  // same ones while a stage moves in before its first key and holds after its last, and otherwise
  // the buffers of the last frame are reused. Per thread, as frames are composed concurrently; the
  // entries of another composer are dropped (a composer's serial is never reused, its address may
  // be).
  struct Live {
    std::uint64_t composer;
    int p, k;
    WarpParams params;
    std::vector<Vec3> samples;
    StagePoints points;
    bool rolls = false;  ///< points.roll_targets are these points'
    bool by_density = false;
  };
  std::vector<std::unique_ptr<Live>>& live =
      PerThread<std::vector<std::unique_ptr<Live>>, struct LiveScratch>();
  std::erase_if(live, [&](const auto& e) { return e->composer != serial_; });
  auto it =
      std::find_if(live.begin(), live.end(), [&](const auto& e) { return e->p == p && e->k == k; });
  if (it == live.end() || !SameBits((*it)->params, params)) {
    if (it == live.end()) it = live.insert(it, std::make_unique<Live>());
    Live& e = **it;
    e.composer = serial_, e.p = p, e.k = k, e.params = params, e.rolls = false;
    e.by_density = by_density;
    // Another panel showing the same warp with the same keys at the same time (ggx's side view
    // and view from above) has worked out the same points this frame: copied, not sampled again
    const auto twin = std::find_if(live.begin(), live.end(), [&](const auto& o) {
      if (o.get() == &e || o->composer != serial_ || o->by_density != by_density) return false;
      const Stage& other = scene.panels[o->p].stages[o->k];
      return other.warp == stage.warp && other.precision == stage.precision &&
             other.integrand == stage.integrand && SameBits(o->params, params);
    });
    if (twin != live.end()) {
      e.samples = (*twin)->samples, e.points = (*twin)->points, e.rolls = (*twin)->rolls;
    } else {
      SampleStage(stage, params, cache_->points(), e.samples);
      PreparePoints(stage, params, e.samples, e.points);
      if (by_density)
        PrepareLogDensities(RelativeDensities(stage, params, cache_->points()), e.points);
    }
  }
  Live& e = **it;
  // The targets' angles only for a move into the stage (a keyframed hold changes them every
  // frame, and does not use them)
  if (moving_in && !e.rolls) {
    PrepareRollTargets(stage, e.points);
    e.rolls = true;
  }
  return e.points;
}

void Composer::DrawPanel(int p, const PanelTime& time, DrawList& list) const {
  const Scene& scene = cache_->scene();
  const Panel& panel = scene.panels[p];
  const TimelineState& state = time.state;
  float px = static_cast<float>(height_) / 1080.0f;
  if (panel.chart) {
    Layout layout = PanelLayout(p);
    if (!panel.title.empty())
      list.items.emplace_back(Text{Vec2f(layout.centre.x, layout.title_y), panel.title, 26 * px,
                                   kText, TextAnchor::Center, true});
    double margin = 0.08 * layout.width;
    DrawChart(*panel.chart, charts_[p], time.chart_t, layout.centre.x - layout.width / 2 + margin,
              layout.centre.y - layout.height / 2, layout.centre.x + layout.width / 2 - margin,
              height_ - 0.02 * height_, px, list);
    return;
  }
  const Stage& a = panel.stages[state.a];
  const Stage& b = panel.stages[state.b];
  WarpParams pa =
      StageParams(a, state.a == state.b ? state.local_t : StageSpan(panel.stages, state.a));
  WarpParams pb = StageParams(b, state.local_t);
  const View& view = panel.view ? *panel.view : scene.view;
  Layout layout = PanelLayout(p);
  const double orbit = time.orbit;
  Camera camera =
      Blend(StageCamera(a, view, layout, orbit), StageCamera(b, view, layout, orbit), state.s);

  // Guides under the points, drawn at full strength and cross-faded during a move; a domain that
  // stays where it is (a disk to a disk) stays drawn, rather than dimming mid-move as two
  // translucent copies would. Planar domains are seen from a camera that does not move: their
  // outlines hold still.
  DrawList guides_a, guides_b;
  DrawDomainOutline(b, pb, camera, 1, px, guides_b);
  if (state.a != state.b) DrawDomainOutline(a, pa, camera, 1, px, guides_a);
  const bool same_guides = state.a == state.b || guides_a.items == guides_b.items;
  // A 3D stage held without an orbit (a view from above) is seen from a camera that does not move
  // either
  const bool still = (!IsSpatial(a.warp->domain()) && !IsSpatial(b.warp->domain())) ||
                     (state.a == state.b && view.orbit_deg_per_s == 0);
  const auto add_guides = [&](DrawList& guides, float alpha) {
    if (alpha <= 0.004f) return;  // as DrawDomainOutline skips a faded-out outline
    for (DrawItem& item : guides.items) {
      std::visit(
          [&](auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Polyline>) x.still = still;
            if constexpr (std::is_same_v<T, Polyline> || std::is_same_v<T, Text>)
              x.color.a *= alpha;
          },
          item);
      list.items.push_back(std::move(item));
    }
  };
  if (!same_guides) add_guides(guides_a, static_cast<float>(1 - state.s));
  add_guides(guides_b, same_guides ? 1.0f : static_cast<float>(state.s));
  if (view.grid_lines && a.warp->dimension() <= 2 && b.warp->dimension() <= 2) {
    if (a.tracks.empty() && b.tracks.empty()) {
      FixedPoints& fixed = *fixed_[p][state.b];
      const bool held = state.a == state.b;
      WarpedGrid& grid = held ? fixed.hold_grid : fixed.move_grid;
      std::call_once(held ? fixed.hold_grid_once : fixed.move_grid_once, [&] {
        grid = PrepareWarpedGrid(a, pa, b, pb, view.grid_resolution, view.color_density);
      });
      DrawWarpedGrid(grid, a, pa, b, pb, state.s, camera, px, list);
    } else {
      DrawWarpedGrid(a, pa, b, pb, state.s, view.grid_resolution, camera, px, list,
                     view.color_density);
    }
  }

  // Points: both stages' (keyframed ones for their parameters now), moved, projected, sorted
  const PointSet& points = cache_->points();
  const StagePoints& sa = PointsOf(p, state.a, pa, false);
  const StagePoints& sb = state.a == state.b ? sa : PointsOf(p, state.b, pb, true);
  int n = points.size();
  const CameraFrame frame = camera.Frame();
  // Scratch kept by each thread from frame to frame: a 10k-point frame no longer allocates and
  // zeroes 400 kB to overwrite it
  std::vector<Vec3>& moved = PerThread<std::vector<Vec3>, struct MovedScratch>();
  // Back to front: by depth, then by id
  std::vector<std::uint64_t>& depth_keys =
      PerThread<std::vector<std::uint64_t>, struct DepthKeyScratch>();
  std::vector<int>& order = PerThread<std::vector<int>, struct OrderScratch>();
  depth_keys.resize(n);
  // Held, the points are where the stage puts them
  const std::vector<Vec3>* world_of = &sa.world;
  if (state.a != state.b) {
    const StageMove move(b, pb, a.warp->domain(), b.warp->domain());
    moved.resize(n);
    move(sa.world, sb.world, sb.roll_targets, state.s, moved);
    world_of = &moved;
  }
  const std::vector<Vec3>& world = *world_of;
  double base =
      view.dot_radius > 0 ? view.dot_radius : 4.6 * std::pow(1024.0 / std::max(n, 1), 0.25);
  float radius = std::max(2.2f, static_cast<float>(std::clamp(base, 1.5, 9.0)) * px);
  // With an integrand, a dot's area is its Monte Carlo weight f/pdf relative to the mean
  const std::vector<float>& size_a = sa.radii;
  const std::vector<float>& size_b = sb.radii;
  // Coloured by density: each stage's derived density, blended on the log scale during a move
  const std::vector<double>& la = sa.log_densities;
  const std::vector<double>& lb = sb.log_densities;
  if (view.color_density)
    DrawDensityBar(layout.centre.x + layout.width / 2 - 70 * px, layout.centre.y, px, list);
  // Coloured by density, every point's colour is worked out first, in id order, eight at a time
  // (one at a time in the loop below they were ~2.6 ms of triangle_formulas' 20k-point frame)
  std::vector<double>& relative = PerThread<std::vector<double>, struct RelativeScratch>();
  std::vector<Rgba>& by_density = PerThread<std::vector<Rgba>, struct DensityColorScratch>();
  if (view.color_density) {
    relative.resize(n);
    by_density.resize(n);
    for (int i = 0; i < n; ++i) {
      double from = la[i], to = lb[i];
      if (!std::isfinite(from)) from = to;
      if (!std::isfinite(to)) to = from;
      relative[i] = std::exp2(Lerp(from, to, state.s));
    }
    ColorsOfDensity(relative.data(), relative.size(), by_density.data());
  }
  const std::vector<Rgba>& point_colors = view.color_density ? by_density : colors_;
  const Highlight& hl = scene.highlight;
  const bool dim_others = !hl.ids.empty() && hl.dim_others;
  // Each point's depth key and its whole dot (place on screen, size, colour), worked out here in
  // id order, reading every array in turn; the dots are then copied into their batches in depth
  // order, one read of a dot each (made in depth order, each dot read its place, sizes, colour
  // and flag from five arrays scattered over 200 kB, each a wait on memory)
  std::vector<Dot>& made = PerThread<std::vector<Dot>, struct MadeScratch>();
  // (non-finite points are not drawn)
  std::vector<std::uint8_t>& shown = PerThread<std::vector<std::uint8_t>, struct ShownScratch>();
  made.resize(n);
  shown.resize(n);
  bool sorted = true;  // as the ids ascend, the keys are sorted when the depths do not descend
  for (int i = 0; i < n; ++i) {
    const Vec3& w = world[i];
    double depth = frame.Depth(w);
    // (a NaN would break the sort's ordering; such points are not drawn anyway)
    if (std::isnan(depth)) depth = -std::numeric_limits<double>::infinity();
    const std::uint64_t key = KeyOfDepth(depth);
    sorted = sorted && !(i > 0 && key < depth_keys[i - 1]);
    depth_keys[i] = key;
    shown[i] = std::isfinite(w.x) && std::isfinite(w.y) && std::isfinite(w.z);
    if (!shown[i]) continue;
    Dot& dot = made[i];
    dot.p = Vec2f(frame.Project(w));
    const float scale = static_cast<float>(
        Lerp(size_a.empty() ? 1.0 : size_a[i], size_b.empty() ? 1.0 : size_b[i], state.s));
    dot.radius = radius * scale;
    dot.color = point_colors[i];
    if (highlighted_[i] != 0)
      dot.radius *= hl.radius_scale;
    else if (dim_others)
      dot.color.a = 0.35f;
  }
  // Planar stages seen from above have one depth: the id order is already sorted
  if (sorted) {
    order.resize(n);
    std::iota(order.begin(), order.end(), 0);
  } else {
    SortByDepth(depth_keys, order);
  }

  DotBatch dots, emphasised;
  dots.outline = std::max(0.7f, 0.2f * radius);
  emphasised.outline = std::max(1.2f, 0.3f * radius);
  emphasised.outline_color = {1, 1, 1, 0.95f};
  dots.dots.reserve(n);
  // In depth order the dots lie all over their array (280 kB for 10k points, which the frame's
  // pixels evict from the cache between frames): the one kAhead on is fetched while this one is
  // copied
  constexpr std::size_t kAhead = 16;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k + kAhead < order.size()) __builtin_prefetch(&made[order[k + kAhead]]);
    const int i = order[k];
    if (!shown[i]) continue;
    (highlighted_[i] != 0 ? emphasised : dots).dots.push_back(made[i]);
  }
  list.items.emplace_back(std::move(dots));
  if (!emphasised.dots.empty()) list.items.emplace_back(std::move(emphasised));

  // Labels: the panel title above, the stage label below, cross-faded during a move
  if (DrawsPanelTitle(scene, panel))
    list.items.emplace_back(Text{Vec2f(layout.centre.x, layout.title_y), panel.title, 26 * px,
                                 kText, TextAnchor::Center, true});
  float label_size = (scene.panels.size() > 2 ? kSmallText : 32.0f) * px;
  auto label = [&](const Stage& stage, float alpha) {
    Rgba c = kText;
    c.a = alpha;
    if (alpha > 0.004f)
      list.items.emplace_back(Text{Vec2f(layout.centre.x, layout.label_y), stage.label, label_size,
                                   c, TextAnchor::Center, false});
  };
  // One label at a time: the old fades out over the first half of the move, the new fades in
  auto estimate = [&](const Stage& stage, const StagePoints& e, float alpha) {
    if (!stage.integrand || alpha <= 0.004f) return;
    Rgba c{0.80f, 0.84f, 0.90f, alpha};
    list.items.emplace_back(
        Text{Vec2f(layout.centre.x, layout.label_y - label_size * 1.5f),
             fmt::format("N = {}   ⟨L_o⟩ = {:.4f}   exact {:.4f}   Var[f/pdf] = {:.4f}",
                         e.world.size(), e.mean, stage.integrand->integral, e.variance),
             kSmallText * px, c, TextAnchor::Center, false});
  };
  float alpha_a = static_cast<float>(std::clamp(1 - 2 * state.s, 0.0, 1.0));
  float alpha_b =
      state.a == state.b ? 1.0f : static_cast<float>(std::clamp(2 * state.s - 1, 0.0, 1.0));
  if (state.a != state.b) {
    label(a, alpha_a);
    estimate(a, sa, alpha_a);
  }
  label(b, alpha_b);
  estimate(b, sb, alpha_b);
}

std::vector<PanelTime> Composer::times(double t) const {
  const Scene& scene = cache_->scene();
  std::vector<PanelTime> times;
  for (std::size_t p = 0; p < scene.panels.size(); ++p)
    times.push_back(PanelTimeOf(static_cast<int>(p),
                                scene.panels[p].chart ? TimelineState{} : panels_[p].timeline.at(t),
                                t));
  return times;
}

DrawList Composer::frame(double t) const {
  return draw(times(t));
}

DrawList Composer::draw(const std::vector<PanelTime>& times) const {
  DrawList list;
  list.width = width_;
  list.height = height_;
  const Scene& scene = cache_->scene();
  for (std::size_t p = 0; p < scene.panels.size(); ++p)
    DrawPanel(static_cast<int>(p), times[p], list);
  if (!scene.title.empty()) {
    float px = static_cast<float>(height_) / 1080.0f;
    list.items.emplace_back(Text{Vec2f(width_ / 2.0f, 0.065f * height_), scene.title, 36 * px,
                                 kText, TextAnchor::Center, true});
  }
  if (const LabelBook* labels = cache_->labels()) labels->attach(list);
  return list;
}

DrawList Composer::still(int panel, int stage) const {
  const Timeline& timeline = panels_[panel].timeline;
  // The last instant of the stage's hold
  double end = stage + 1 < static_cast<int>(cache_->scene().panels[panel].stages.size())
                   ? timeline.start(stage + 1) - 1e-9
                   : timeline.duration();
  DrawList list;
  list.width = width_;
  list.height = height_;
  TimelineState state{stage, stage, 0, end - timeline.start(stage)};
  DrawPanel(panel, PanelTimeOf(panel, state, end), list);
  if (const LabelBook* labels = cache_->labels()) labels->attach(list);
  return list;
}

}  // namespace warpreel
