// Turns a TOML tree into a Scene, checking every key, type and range on the way.
#include <algorithm>
#include <cmath>

#include "math/names.h"
#include "scene/load.h"
#include "scene/own_warps.h"
#include "scene/toml_nodes.h"
#include "warps/adapter.h"

namespace warpreel {
namespace {

constexpr std::string_view kTopKeys[] = {"title", "points", "warp",     "stage",
                                         "panel", "view",   "highlight"};
constexpr std::string_view kPointKeys[] = {"pattern", "count", "seed", "u"};
constexpr std::string_view kStageKeys[] = {"warp",      "label",     "hold", "transition",
                                           "precision", "integrand", "move"};
constexpr std::string_view kMoves[] = {"straight", "roll_press"};
constexpr std::string_view kPanelKeys[] = {"title", "stage", "view"};
constexpr std::string_view kViewKeys[] = {"elevation",  "azimuth",    "orbit",
                                          "scale",      "grid_lines", "grid_resolution",
                                          "dot_radius", "axes",       "color"};
constexpr std::string_view kHighlightKeys[] = {"ids", "row", "column", "radius_scale",
                                               "dim_others"};
constexpr std::string_view kTrackKeys[] = {"keys", "ease"};
constexpr std::string_view kEasings[] = {"linear", "smooth", "cubic"};
// A blog animation has a handful of stages; thousands would only make each frame slow to find.
constexpr std::size_t kMaxStages = 1000;

double SecondsAt(const toml::node& node, std::string_view key) {
  double v = NumberAt(node, key);
  if (v < 0) FailAt(node.source(), "{} must be >= 0 seconds, not {}", key, v);
  if (v > 3600) FailAt(node.source(), "{} = {} s is longer than an hour", key, v);
  return v;
}

Vec3 VectorAt(const toml::node& node, std::string_view key) {
  const toml::array& a = ArrayAt(node, key);
  if (a.size() != 2 && a.size() != 3)
    FailAt(node.source(), "{} must be [x, y] or [x, y, z], not {} numbers", key, a.size());
  Vec3 v(0);
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<int>(i)] = NumberAt(a[i], key);
  return v;
}

ParamTrack TrackAt(const toml::table& t, std::string_view key) {
  ParamTrack track;
  track.name = std::string(key);
  for (auto&& [k, v] : t)
    RejectUnknownKey(k, v, kTrackKeys, fmt::format("the keyframes of {}", key));
  const toml::node* keys = t.get("keys");
  if (!keys) FailAt(t.source(), "keyframes of {} need keys = [[t, value], ...]", key);
  for (const toml::node& kv : ArrayAt(*keys, "keys")) {
    const toml::array& pair = ArrayAt(kv, "a keyframe");
    if (pair.size() != 2)
      FailAt(kv.source(), "a keyframe is [t, value], not {} numbers", pair.size());
    Keyframe k{SecondsAt(pair[0], "keyframe time"), NumberAt(pair[1], key)};
    if (!track.keys.empty() && k.t <= track.keys.back().t)
      FailAt(kv.source(), "keyframe times must increase ({} after {})", k.t, track.keys.back().t);
    track.keys.push_back(k);
  }
  if (track.keys.empty())
    FailAt(keys->source(), "keyframes of {} need at least one [t, value]", key);
  if (const toml::node* ease = t.get("ease")) {
    const std::string& name = StringAt(*ease, "ease");
    auto it = std::find(std::begin(kEasings), std::end(kEasings), name);
    if (it == std::end(kEasings))
      FailAt(ease->source(), "unknown easing \"{}\"{}", name, DidYouMean(name, kEasings));
    track.easing = static_cast<Easing>(it - std::begin(kEasings));
  }
  return track;
}

Stage StageAt(const toml::node& node, const WarpLookup& warps) {
  const toml::table& t = TableAt(node, "a stage");
  Stage stage;
  stage.where = Where(t.source());
  const toml::node* warp = t.get("warp");
  if (!warp) FailAt(t.source(), "this stage has no warp (add warp = \"square\", for example)");
  const std::string& name = StringAt(*warp, "warp");
  stage.warp = warps.find(name);
  if (!stage.warp) {
    auto names = warps.names();
    FailAt(warp->source(), "unknown warp \"{}\"{}", name, DidYouMean(name, names));
  }
  stage.label = stage.warp->name();
  stage.params = stage.warp->defaults();
  std::vector<std::string_view> allowed(std::begin(kStageKeys), std::end(kStageKeys));
  for (const ParamSpec& p : stage.warp->params()) allowed.push_back(p.name);
  for (auto&& [k, v] : t) {
    RejectUnknownKey(k, v, allowed, fmt::format("a {} stage", name));
    std::string_view key = k.str();
    if (key == "warp") continue;
    if (key == "label")
      stage.label = TextAt(v, key, kMaxTextBytes), stage.label_where = Where(v.source());
    else if (key == "hold")
      stage.hold = SecondsAt(v, key);
    else if (key == "transition")
      stage.transition = SecondsAt(v, key);
    else if (key == "move") {
      const std::string& m = StringAt(v, key);
      auto it = std::find(std::begin(kMoves), std::end(kMoves), m);
      if (it == std::end(kMoves))
        FailAt(v.source(), "unknown move \"{}\"{}", m, DidYouMean(m, kMoves));
      stage.move = static_cast<Move>(it - std::begin(kMoves));
    } else if (key == "precision") {
      const std::string& p = StringAt(v, key);
      if (p != "double" && p != "float")
        FailAt(v.source(), "precision must be \"double\" or \"float\", not \"{}\"", p);
      stage.precision = p == "float" ? Precision::Float : Precision::Double;
    } else if (key == "integrand") {
      const std::string& i = StringAt(v, key);
      stage.integrand = FindIntegrand(i);
      if (!stage.integrand) {
        std::vector<std::string_view> names;
        for (const Integrand& known : Integrands()) names.push_back(known.name);
        FailAt(v.source(), "unknown integrand \"{}\"{}", i, DidYouMean(i, names));
      }
      Domain d = stage.warp->domain();
      if (d != Domain::Hemisphere && d != Domain::Sphere)
        FailAt(v.source(), "an integrand is over directions; {} samples the {}", name,
               DomainName(d));
    } else if (Vec3* vec = stage.params.Vector(key)) {
      *vec = VectorAt(v, key);
    } else if (double* x = stage.params.Scalar(key)) {
      if (const toml::table* kt = v.as_table()) {
        stage.tracks.push_back(TrackAt(*kt, key));
        *x = stage.tracks.back().keys.front().value;
      } else {
        *x = NumberAt(v, key);
      }
    }
  }
  // Every value a parameter takes, fixed or keyframed, must be valid for the warp: each range at
  // the value that breaks it, then what involves several parameters (a degenerate triangle)
  auto check = [&](const WarpParams& params, const toml::source_region& at) {
    if (std::string problem = stage.warp->validate(params); !problem.empty())
      FailAt(at, "{}: {}", name, problem);
  };
  for (const ParamSpec& spec : stage.warp->params())
    if (const toml::node* given = t.get(spec.name); given && !given->is_table())
      if (std::string problem = ValidateParamRanges({&spec, 1}, stage.params); !problem.empty())
        FailAt(given->source(), "{}: {}", name, problem);
  for (const ParamTrack& track : stage.tracks) {
    const toml::array& keys = *t.get(track.name)->as_table()->get("keys")->as_array();
    for (std::size_t i = 0; i < track.keys.size(); ++i) {
      WarpParams p = stage.params;
      *p.Scalar(track.name) = track.keys[i].value;
      check(p, keys[i].as_array()->get(1)->source());
    }
  }
  check(stage.params, t.source());
  return stage;
}

std::vector<Stage> StagesAt(const toml::node& node, const toml::source_region& owner,
                            const WarpLookup& warps) {
  std::vector<Stage> stages;
  if (node.is_table())
    FailAt(node.source(),
           "write [[stage]] (or [[panel.stage]]) with two brackets: stages are a list of tables");
  const toml::array& list = ArrayAt(node, "stage");
  if (list.size() > kMaxStages)
    FailAt(owner, "{} stages are more than the {} a scene may have", list.size(), kMaxStages);
  for (const toml::node& s : list) stages.push_back(StageAt(s, warps));
  if (stages.empty())
    FailAt(owner, "the stage list is empty; add at least one [[stage]] with a warp");
  double length = stages[0].hold;
  for (std::size_t i = 1; i < stages.size(); ++i) length += stages[i].transition + stages[i].hold;
  if (length == 0 && stages.size() > 1)
    FailAt(owner,
           "every hold and transition is 0, so only the last of the {} stages would be seen; give "
           "one a hold",
           stages.size());
  // The roll and press starts from the square and ends on a sphere
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (stages[i].move != Move::RollPress) continue;
    const toml::node& at = *list[i].as_table()->get("move");
    if (i == 0)
      FailAt(at.source(),
             "the first stage has no move into it; move = \"roll_press\" belongs to a later stage");
    const Domain from = stages[i - 1].warp->domain(), to = stages[i].warp->domain();
    if (from != Domain::Square || (to != Domain::Hemisphere && to != Domain::Sphere))
      FailAt(at.source(),
             "move = \"roll_press\" rolls a square onto a hemisphere or sphere, not {} onto {}",
             stages[i - 1].warp->name(), stages[i].warp->name());
  }
  // Keyframe times count from the start of the stage's transition (its hold, for the first)
  for (std::size_t i = 0; i < stages.size(); ++i) {
    double span = (i == 0 ? 0.0 : stages[i].transition) + stages[i].hold;
    for (const ParamTrack& track : stages[i].tracks)
      if (track.keys.back().t > span)
        FailAt(list[i].as_table()->get(track.name)->source(),
               "a keyframe of {} at t = {} s lies outside its stage, which lasts {} s", track.name,
               track.keys.back().t, span);
  }
  return stages;
}

void ReadPoints(const toml::table& t, Scene& scene, long max_count) {
  for (auto&& [k, v] : t) {
    RejectUnknownKey(k, v, kPointKeys, "[points]");
    std::string_view key = k.str();
    if (key == "pattern") {
      const std::string& p = StringAt(v, key);
      auto it = std::find(kPatternNames.begin(), kPatternNames.end(), p);
      if (it == kPatternNames.end())
        FailAt(v.source(), "unknown point pattern \"{}\"{}", p, DidYouMean(p, kPatternNames));
      scene.pattern = static_cast<Pattern>(it - kPatternNames.begin());
    } else if (key == "count") {
      long n = IntegerAt(v, key);
      if (n <= 0) FailAt(v.source(), "count must be at least 1, not {}", n);
      if (n > max_count)
        FailAt(v.source(), "count = {} is more than {} points (about {:.0f} MB per stage){}", n,
               max_count, static_cast<double>(n) * 24 / 1e6,
               max_count < kMaxHugePointCount ? "; pass --allow-huge to insist" : "");
      scene.count = static_cast<int>(n);
    } else if (key == "seed") {
      long s = IntegerAt(v, key);
      if (s < 0) FailAt(v.source(), "seed must be >= 0, not {}", s);
      scene.seed = static_cast<std::uint64_t>(s);
    } else if (key == "u") {
      for (const toml::node& row : ArrayAt(v, key)) {
        const toml::array& a = ArrayAt(row, "a point of u");
        if (a.empty() || a.size() > 4)
          FailAt(row.source(), "a point of u has 1 to 4 uniforms, not {}", a.size());
        std::array<double, 4> u{0.5, 0.5, 0.5, 0.5};
        for (std::size_t i = 0; i < a.size(); ++i) {
          double x = NumberAt(a[i], "u");
          if (x < 0 || x >= 1) FailAt(a[i].source(), "uniforms lie in [0, 1), not {}", x);
          u[i] = x;
        }
        scene.explicit_u.push_back(u);
        if (scene.explicit_u.size() > static_cast<std::size_t>(max_count))
          FailAt(row.source(), "more than {} explicit points", max_count);
      }
    }
  }
  if (scene.pattern == Pattern::Explicit) {
    if (scene.explicit_u.empty())
      FailAt(t.source(), "pattern = \"explicit\" needs u = [[u1, u2], ...]");
    scene.count = static_cast<int>(scene.explicit_u.size());
  } else if (!scene.explicit_u.empty()) {
    FailAt(t.get("u")->source(), "u is only read with pattern = \"explicit\"");
  }
}

void ReadView(const toml::table& t, View& view) {
  for (auto&& [k, v] : t) {
    RejectUnknownKey(k, v, kViewKeys, "[view]");
    std::string_view key = k.str();
    // clang before 16 cannot capture a structured binding
    auto in_range = [&, &v = v](double lo, double hi) {
      double x = NumberAt(v, key);
      if (x < lo || x > hi) FailAt(v.source(), "{} must lie in [{}, {}], not {}", key, lo, hi, x);
      return x;
    };
    if (key == "elevation")
      view.elevation_deg = in_range(-90, 90);
    else if (key == "azimuth")
      view.azimuth_deg = in_range(-360, 360);
    else if (key == "orbit")
      view.orbit_deg_per_s = in_range(-360, 360);
    else if (key == "scale")
      view.scale = in_range(0.05, 20);
    else if (key == "grid_lines")
      view.grid_lines = BoolAt(v, key);
    else if (key == "grid_resolution")
      view.grid_resolution = static_cast<int>(in_range(1, 64));
    else if (key == "dot_radius")
      view.dot_radius = in_range(0, 50);
    else if (key == "axes")
      view.show_axes = BoolAt(v, key);
    else if (key == "color") {
      const std::string& c = StringAt(v, key);
      if (c != "u" && c != "density")
        FailAt(v.source(),
               "color is \"u\" (each point keeps the colour of its uniforms) or "
               "\"density\" (the density the map derives at it), not \"{}\"",
               c);
      view.color_density = c == "density";
    }
  }
}

void ReadHighlight(const toml::table& t, Scene& scene) {
  Highlight& h = scene.highlight;
  int n = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(scene.count))));
  for (auto&& [k, v] : t) {
    RejectUnknownKey(k, v, kHighlightKeys, "[highlight]");
    std::string_view key = k.str();
    auto id_at = [&](const toml::node& node, long limit) {
      long i = IntegerAt(node, key);
      if (i < 0 || i >= limit)
        FailAt(node.source(), "{} must lie in [0, {}), not {}", key, limit, i);
      return static_cast<int>(i);
    };
    if (key == "ids") {
      for (const toml::node& id : ArrayAt(v, key)) h.ids.push_back(id_at(id, scene.count));
    } else if (key == "row" || key == "column") {
      int line = id_at(v, n);
      for (int i = 0; i < scene.count; ++i)
        if ((key == "row" ? i / n : i % n) == line) h.ids.push_back(i);
    } else if (key == "radius_scale") {
      h.radius_scale = static_cast<float>(NumberAt(v, key));
      if (h.radius_scale < 0.5f || h.radius_scale > 10)
        FailAt(v.source(), "radius_scale must lie in [0.5, 10], not {}", h.radius_scale);
    } else if (key == "dim_others") {
      h.dim_others = BoolAt(v, key);
    }
  }
  std::sort(h.ids.begin(), h.ids.end());
  h.ids.erase(std::unique(h.ids.begin(), h.ids.end()), h.ids.end());
}

}  // namespace

Panel ChartPanelAt(const toml::table& t, const WarpLookup& warps);

Scene SceneFromTable(const toml::table& root, const std::string& source, const std::string& name,
                     bool allow_huge) {
  Scene scene;
  scene.name = name;
  scene.source = source;
  for (auto&& [k, v] : root) RejectUnknownKey(k, v, kTopKeys, "the scene");
  if (const toml::node* title = root.get("title"))
    scene.title = TextAt(*title, "title", kMaxTextBytes), scene.title_where = Where(title->source());
  if (const toml::node* points = root.get("points"))
    ReadPoints(TableAt(*points, "points"), scene, allow_huge ? kMaxHugePointCount : kMaxPointCount);
  if (const toml::node* view = root.get("view")) ReadView(TableAt(*view, "view"), scene.view);
  if (const toml::node* own = root.get("warp")) scene.warps = OwnWarpsAt(*own);
  const WarpLookup warps{scene.warps};
  const toml::node* stages = root.get("stage");
  const toml::node* panels = root.get("panel");
  if (stages && panels)
    FailAt(panels->source(), "a scene has either [[stage]] or [[panel]], not both");
  if (!stages && !panels)
    FailAt(root.source(),
           "the scene has no [[stage]]; add one with warp = \"square\", for example");
  if (stages) {
    scene.panels.push_back({scene.title, scene.title_where, StagesAt(*stages, stages->source(), warps),
                            std::nullopt, std::nullopt});
  } else {
    for (const toml::node& p : ArrayAt(*panels, "panel")) {
      const toml::table& t = TableAt(p, "a panel");
      if (t.get("kind")) {
        scene.panels.push_back(ChartPanelAt(t, warps));
        continue;
      }
      for (auto&& [k, v] : t) RejectUnknownKey(k, v, kPanelKeys, "a [[panel]]");
      Panel panel;
      if (const toml::node* title = t.get("title"))
        panel.title = TextAt(*title, "title", kMaxTextBytes), panel.title_where = Where(title->source());
      const toml::node* s = t.get("stage");
      if (!s) FailAt(t.source(), "this panel has no [[panel.stage]]");
      panel.stages = StagesAt(*s, t.source(), warps);
      if (const toml::node* view = t.get("view")) {
        panel.view = scene.view;
        ReadView(TableAt(*view, "view"), *panel.view);
      }
      scene.panels.push_back(std::move(panel));
    }
    if (scene.panels.empty()) FailAt(panels->source(), "the panel list is empty");
    if (scene.panels.size() > 6)
      FailAt(panels->source(), "at most 6 panels fit a frame, not {}", scene.panels.size());
  }
  scene.dimension = 2;
  for (const Panel& panel : scene.panels)
    for (const Stage& stage : panel.stages)
      scene.dimension = std::max(scene.dimension, stage.warp->dimension());
  if (const toml::node* h = root.get("highlight")) ReadHighlight(TableAt(*h, "highlight"), scene);
  return scene;
}

}  // namespace warpreel
