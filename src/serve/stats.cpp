#include "serve/stats.h"

#include <algorithm>

#include <fmt/format.h>

#include "anim/timeline.h"
#include "math/error.h"
#include "render/colormap.h"
#include "serve/json.h"

namespace warpreel::serve {
namespace {

// Every parameter at full precision: two settings share a result only when they are equal
std::string CacheKey(const Warp& warp, const WarpParams& p) {
  // A scene's own warp has its formulas in its description: an edited file makes a new key
  std::string key = fmt::format("{} {}", warp.name(), warp.description());
  for (const ParamSpec& spec : warp.params()) {
    if (spec.vector) {
      const Vec3& v = *p.Vector(spec.name);
      key += fmt::format(" {} {} {}", v.x, v.y, v.z);
    } else {
      key += fmt::format(" {}", *p.Scalar(spec.name));
    }
  }
  return key;
}

// A dark-to-light ramp in OKLab, so equal steps in count look like equal steps in brightness
Rgba Heat(double v) {
  v = std::clamp(v, 0.0, 1.0);
  double hue = 4.4 - 2.6 * v;
  return OklabToSrgb(0.16 + 0.8 * v, 0.12 * std::cos(hue) * (1 - 0.5 * v),
                     0.12 * std::sin(hue) * (1 - 0.5 * v));
}

}  // namespace

ViewedStage StageOfView(const Scene& scene, const ViewQuery& q) {
  const Panel& panel = scene.panels[q.panel];
  if (panel.stages.empty())
    throw UserError(
        fmt::format("panel={}: a chart of estimates, with no warp to test", q.panel + 1));
  ViewedStage v;
  v.panel = q.panel;
  if (q.stage) {
    // As Composer::still: the end of the hold, keyframes at their last value
    v.stage = *q.stage;
    v.params = StillParams(panel.stages, v.stage);
  } else {
    TimelineState state = Timeline(panel).at(FrameTime(q.frame));
    v.stage = state.b;
    v.params = ParamsAt(panel.stages[v.stage], state.local_t);
  }
  v.data = &panel.stages[v.stage];
  return v;
}

StageStats TestStage(const Warp& warp, const WarpParams& params) {
  StageStats stats;
  ChiSquareOptions options;
  options.samples = kChiSquareSamples;
  stats.result = ChiSquareTest(warp, params, options, &stats.histogram);
  return stats;
}

std::shared_ptr<const StageStats> StatsCache::Get(const Warp& warp, const WarpParams& params) {
  std::string key = CacheKey(warp, params);
  {
    std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->second;
      }
  }
  auto stats = std::make_shared<StageStats>(TestStage(warp, params));
  std::lock_guard lock(mutex_);
  entries_.emplace_front(std::move(key), stats);
  if (entries_.size() > kCapacity) entries_.pop_back();
  return stats;
}

std::string StatsJson(const ViewedStage& v, const StageStats& stats) {
  const ChiSquareResult& r = stats.result;
  const Warp& warp = *v.data->warp;
  return fmt::format(
      "{{\"panel\":{},\"stage\":{},\"warp\":{},\"params\":{},\"samples\":{},\"cells\":{},"
      "\"statistic\":{},\"dof\":{},\"p_value\":{},\"significance\":{},\"passed\":{},"
      "\"expected_to_fail\":{},\"reason\":{},\"resolution\":[{},{},{}]}}",
      v.panel + 1, v.stage + 1, JsonString(r.warp), JsonString(r.params), r.samples, r.cells,
      JsonNumber(r.statistic), r.dof, JsonNumber(r.p_value), JsonNumber(r.significance),
      JsonBool(r.passed), JsonBool(warp.expected_to_fail_check()), JsonString(r.reason),
      stats.histogram.resolution[0], stats.histogram.resolution[1], stats.histogram.resolution[2]);
}

DrawList HistogramDrawList(const ViewedStage& v, const StageStats& stats, int width, int height) {
  const Histogram& h = stats.histogram;
  const ChiSquareResult& r = stats.result;
  DrawList list;
  list.width = width, list.height = height;
  // Sizes are for a 1920-wide picture; the page asks for a wide, short one
  float px = static_cast<float>(width) / 1920.0f;
  const Rgba text{0.86f, 0.88f, 0.92f, 1}, dim{0.62f, 0.66f, 0.72f, 1};
  std::string verdict = std::isfinite(r.p_value) ? fmt::format("p = {:.3g}", r.p_value) : r.reason;
  // Two lines: a triangle's vertices alone fill a narrow picture's width
  list.items.emplace_back(Text{Vec2f(width / 2.0f, 46 * px),
                               fmt::format("stage {}: {}   χ² = {:.1f}, {} dof   {}", v.stage + 1,
                                           r.warp, r.statistic, r.dof, verdict),
                               32 * px, text, TextAnchor::Center, true});
  if (!r.params.empty())
    list.items.emplace_back(
        Text{Vec2f(width / 2.0f, 84 * px), r.params, 24 * px, dim, TextAnchor::Center, false});
  if (h.size() <= 1 || h.observed.size() != h.expected.size()) return list;

  // Cube and space grids are summed along their third axis: what the eye can read is a map
  const auto& [nx, ny, nz] = h.resolution;
  std::vector<double> observed(nx * ny, 0.0), expected(nx * ny, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        observed[i + nx * j] += h.observed[h.Index(i, j, k)];
        expected[i + nx * j] += h.expected[h.Index(i, j, k)];
      }
  double top = std::max(*std::max_element(observed.begin(), observed.end()),
                        *std::max_element(expected.begin(), expected.end()));
  if (!(top > 0)) top = 1;

  float margin = 90 * px, gap = 110 * px, header = 140 * px, footer = 90 * px;
  float cell = std::min((width - 2 * margin - gap) / 2 / nx, (height - header - footer) / ny);
  float map_w = cell * nx, map_h = cell * ny;
  float x0 = (width - 2 * map_w - gap) / 2, y0 = header + (height - header - footer - map_h) / 2;
  auto draw_map = [&](const std::vector<double>& counts, float left, const std::string& title) {
    list.items.emplace_back(Rect{Vec2f(left, y0), Vec2f(left + map_w, y0 + map_h), Heat(0)});
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        double c = counts[i + nx * j];
        if (c <= 0) continue;
        // s1 grows upwards, as the axes of a plot; a square-root scale keeps the tails visible
        // beside a sharp peak
        float x = left + i * cell, y = y0 + (ny - 1 - j) * cell;
        list.items.emplace_back(
            Rect{Vec2f(x, y), Vec2f(x + cell, y + cell), Heat(std::sqrt(c / top))});
      }
    list.items.emplace_back(
        Text{Vec2f(left, y0 - 18 * px), title, 26 * px, text, TextAnchor::Left, false});
    list.items.emplace_back(Text{Vec2f(left, y0 + map_h + 32 * px),
                                 fmt::format("{} →,  {} ↑", h.map.axes[0].name, h.map.axes[1].name),
                                 22 * px, dim, TextAnchor::Left, false});
  };
  draw_map(observed, x0, fmt::format("observed: {} independent samples", r.samples));
  draw_map(expected, x0 + map_w + gap, "expected: the pdf integrated over each cell");
  list.items.emplace_back(Text{Vec2f(width / 2.0f, height - 18 * px),
                               "brightness: square root of the count, one scale for both",
                               kSmallText * px, dim, TextAnchor::Center, false});
  return list;
}

}  // namespace warpreel::serve
