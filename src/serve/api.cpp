#include "serve/api.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "anim/timeline.h"
#include "math/error.h"
#include "render/compose.h"
#include "render/labels.h"
#include "scene/load.h"
#include "serve/json.h"

namespace warpreel::serve {
namespace {

/// A slider's range and scale for a parameter: the practical part of its valid range.
struct SliderRange {
  double lo, hi;
  bool log;
};

SliderRange SliderFor(const ParamSpec& spec, double value) {
  SliderRange s{spec.min, spec.max, spec.log_scale};
  if (spec.slider_min != 0 || spec.slider_max != 0)
    s = {spec.slider_min, spec.slider_max, spec.log_scale};
  else if (!(spec.max - spec.min < 1e6))
    s = {value - 10, value + 10, false};
  // Inside the valid range, and wide enough to reach the scene's own value
  s.lo = std::max(s.lo, spec.min);
  s.hi = std::min(s.hi, spec.max);
  if (std::isfinite(value)) s.lo = std::min(s.lo, value), s.hi = std::max(s.hi, value);
  if (s.log && s.lo <= 0) s.log = false;
  return s;
}

std::string ParamJson(const Stage& stage, const ParamSpec& spec) {
  std::string value;
  if (spec.vector) {
    const Vec3& v = *stage.params.Vector(spec.name);
    value = fmt::format("[{},{},{}]", JsonNumber(v.x), JsonNumber(v.y), JsonNumber(v.z));
  } else {
    value = JsonNumber(*stage.params.Scalar(spec.name));
  }
  bool keyframed = std::any_of(stage.tracks.begin(), stage.tracks.end(),
                               [&](const ParamTrack& t) { return t.name == spec.name; });
  std::string slider = "null";
  if (!spec.vector) {
    SliderRange s = SliderFor(spec, *stage.params.Scalar(spec.name));
    slider = fmt::format("{{\"lo\":{},\"hi\":{},\"log\":{}}}", JsonNumber(s.lo), JsonNumber(s.hi),
                         JsonBool(s.log));
  }
  return fmt::format(
      "{{\"name\":{},\"vector\":{},\"value\":{},\"min\":{},\"max\":{},\"min_open\":{},"
      "\"max_open\":{},\"doc\":{},\"keyframed\":{},\"slider\":{}}}",
      JsonString(spec.name), JsonBool(spec.vector), value, JsonNumber(spec.min),
      JsonNumber(spec.max), JsonBool(spec.min_open), JsonBool(spec.max_open), JsonString(spec.doc),
      JsonBool(keyframed), slider);
}

std::string PanelJson(const Panel& panel, int p, bool panels_in_file) {
  Timeline timeline(panel);
  std::string stages;
  for (int k = 0; k < static_cast<int>(panel.stages.size()); ++k) {
    const Stage& s = panel.stages[k];
    std::string params;
    for (const ParamSpec& spec : s.warp->params()) {
      if (!params.empty()) params += ',';
      params += ParamJson(s, spec);
    }
    stages += fmt::format(
        "{}{{\"warp\":{},\"label\":{},\"domain\":{},\"start\":{},\"transition\":{},\"hold\":{},"
        "\"path\":{},\"expected_to_fail\":{},\"params\":[{}]}}",
        k ? "," : "", JsonString(s.warp->name()), JsonString(s.label),
        JsonString(DomainName(s.warp->domain())), JsonNumber(timeline.start(k)),
        JsonNumber(k == 0 ? 0.0 : s.transition), JsonNumber(s.hold),
        JsonString(StagePath(panels_in_file, p, k)), JsonBool(s.warp->expected_to_fail_check()),
        params);
  }
  // A chart panel's own numbers, as its [[panel]] keys name them
  std::string chart = "null";
  double duration = timeline.duration();
  if (const std::optional<ChartPanel>& c = panel.chart) {
    duration = c->step * static_cast<double>(c->sample_counts.size());
    chart = fmt::format("{{\"estimates\":{},\"seed\":{},\"path\":{}}}", c->estimator.estimates,
                        c->estimator.seed, JsonString(fmt::format("panel.{}", p + 1)));
  }
  return fmt::format("{{\"title\":{},\"chart\":{},\"duration\":{},\"stages\":[{}]}}",
                     JsonString(panel.title), chart, JsonNumber(duration), stages);
}

// The options of `warpreel render` and `warpreel stage` that every command of a view shares
std::string SceneArgs(const std::string& scene_arg, const ViewQuery& q) {
  std::string args = ShellQuote(scene_arg);
  if (q.width == kWidth && q.height == kHeight)
    args += " --quality preview";
  else
    args += fmt::format(" --quality preview --size {}x{}", q.width, q.height);
  for (const std::string& set : q.sets) args += " --set " + ShellQuote(set);
  return args;
}

}  // namespace

std::string StagePath(bool panels_in_file, int panel, int stage) {
  return panels_in_file ? fmt::format("panel.{}.stage.{}", panel + 1, stage + 1)
                        : fmt::format("stage.{}", stage + 1);
}

bool PanelsInFile(const std::string& scene_arg, const Scene& scene) {
  // A scene of [[stage]] is one panel of stages; a no-op override of its first stage's hold
  // tells it from a single [[panel]]
  if (scene.panels.size() != 1 || scene.panels[0].stages.empty()) return true;
  try {
    LoadScene(scene_arg, {fmt::format("stage.1.hold={}", scene.panels[0].stages[0].hold)});
    return false;
  } catch (const UserError&) {
    return true;
  }
}

std::string SceneJson(const Scene& scene, bool panels_in_file) {
  std::string panels, patterns;
  for (int p = 0; p < static_cast<int>(scene.panels.size()); ++p) {
    if (p) panels += ',';
    panels += PanelJson(scene.panels[p], p, panels_in_file);
  }
  for (std::string_view name : kPatternNames) {
    if (!patterns.empty()) patterns += ',';
    patterns += JsonString(name);
  }
  double duration = SceneDuration(scene);
  return fmt::format(
      "{{\"name\":{},\"title\":{},\"source\":{},\"duration\":{},\"fps\":{},\"frames\":{},"
      "\"width\":{},\"height\":{},\"points\":{{\"pattern\":{},\"count\":{},\"seed\":{},"
      "\"dimension\":{},\"patterns\":[{}],\"max_count\":{}}},\"view\":{{\"grid_lines\":{}}},"
      "\"highlight\":{{\"ids\":{}}},\"panels_in_file\":{},\"panels\":[{}]}}",
      JsonString(scene.name), JsonString(scene.title), JsonString(scene.source),
      JsonNumber(duration), kFps, FrameCount(duration, kFps), kWidth, kHeight,
      JsonString(kPatternNames[static_cast<int>(scene.pattern)]), scene.count, scene.seed,
      scene.dimension, patterns, kMaxPoints, JsonBool(scene.view.grid_lines),
      scene.highlight.ids.size(), JsonBool(panels_in_file), panels);
}

DrawList ViewDrawList(const Scene& scene, const ViewQuery& q, MathMode math) {
  // The labels as render draws them: after the scene's first picture they come from the cache
  const auto typeset = [math](const Scene& s) {
    return std::make_shared<const LabelBook>(TypesetLabels(s, math));
  };
  if (q.stage) {
    Scene single = scene;
    single.panels = {scene.panels[q.panel]};
    StageCache cache(single);
    cache.set_labels(typeset(single));
    return Composer(cache, q.width, q.height).still(0, *q.stage);
  }
  StageCache cache(scene);
  cache.set_labels(typeset(scene));
  return Composer(cache, q.width, q.height).frame(FrameTime(q.frame));
}

std::string CommandJson(const std::string& scene_arg, const Scene& scene, const ViewQuery& q) {
  std::string args = SceneArgs(scene_arg, q);
  std::string render = "warpreel render " + args;
  std::string still;
  if (q.stage) {
    std::string panel = scene.panels.size() > 1 ? fmt::format(" --panel {}", q.panel + 1) : "";
    still = fmt::format("warpreel stage {} --stage {}{} -o {}", args, *q.stage + 1, panel,
                        ShellQuote(fmt::format("{}_stage{}.png", scene.name, *q.stage + 1)));
  } else {
    still = fmt::format("warpreel render {} --frames {}:{} --png-frames frames", args, q.frame,
                        q.frame + 1);
  }
  return fmt::format("{{\"render\":{},\"still\":{}}}", JsonString(render), JsonString(still));
}

}  // namespace warpreel::serve
