// warpreel stage: one stage as a still (PNG or SVG) and its points as CSV.
#include <cmath>
#include <filesystem>
#include <optional>
#include <type_traits>
#include <variant>

#include <fmt/format.h>

#include "anim/timeline.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/output.h"
#include "math/error.h"
#include "math/names.h"
#include "render/compose.h"
#include "render/raster.h"
#include "render/svg.h"
#include "serve/stats.h"
#include "stats/jacobian.h"

namespace warpreel {
namespace {

struct StageOptions {
  SceneOptions scene;
  FrameOptions frame;
  std::string stage;
  int panel = 1;
  std::string output;
  std::string points;
  bool histogram = false;
};

int StageIndex(const Panel& panel, const std::string& which) {
  int n = static_cast<int>(panel.stages.size());
  if (panel.chart)
    throw UserError(
        "this panel is a histogram of estimates; it has no stages (render the scene instead)");
  char* end = nullptr;
  long k = std::strtol(which.c_str(), &end, 10);
  if (!which.empty() && *end == '\0') {
    if (k < 1 || k > n)
      throw UserError(fmt::format("--stage {}: the scene has stages 1 to {}", which, n));
    return static_cast<int>(k - 1);
  }
  std::vector<std::string_view> names;
  for (int i = 0; i < n; ++i) {
    if (panel.stages[i].warp->name() == which) return i;
    names.push_back(panel.stages[i].warp->name());
  }
  throw UserError(fmt::format("--stage {}: no stage of this scene uses that warp{}", which,
                              DidYouMean(which, names)));
}

/// id, u, the position, the warp's own pdf there and the density derived from the map (empty
/// where the warp states no pdf, where the map has no square Jacobian, or where the differences
/// straddle a branch of the map).
std::string PointsCsv(const StageCache& cache, const Stage& stage, const WarpParams& params,
                      const std::vector<Vec3>& x) {
  const PointSet& points = cache.points();
  const Warp& warp = *stage.warp;
  int d = points.dimension;
  int coords = DomainDimension(warp.domain());
  bool single = stage.precision == Precision::Float;
  std::string csv = "id";
  for (int k = 1; k <= d; ++k) csv += fmt::format(",u{}", k);
  csv += coords == 3 ? ",x,y,z" : ",x,y";
  csv += ",pdf,pdf_jacobian\n";
  auto number = [](double v) {
    return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string();
  };
  csv.reserve(static_cast<std::size_t>(points.size()) * 24 * (d + coords));
  auto out = std::back_inserter(csv);
  for (int i = 0; i < points.size(); ++i) {
    fmt::format_to(out, "{}", i);
    for (int k = 0; k < d; ++k) fmt::format_to(out, ",{:.17g}", points.point(i)[k]);
    for (int k = 0; k < coords; ++k) {
      if (single)
        fmt::format_to(out, ",{:.9g}", static_cast<float>(x[i][k]));
      else
        fmt::format_to(out, ",{:.17g}", x[i][k]);
    }
    double pdf = warp.has_pdf() ? warp.pdf(x[i], params) : std::nan("");
    MapDensity derived = DensityFromMap(warp, params, {points.point(i), 4});
    fmt::format_to(out, ",{},{}\n", number(pdf), number(derived.density));
  }
  return csv;
}

// The items of from drawn into into, moved right by dx pixels.
void AppendShifted(DrawList& into, DrawList from, float dx) {
  Vec2f d(dx, 0.0f);
  for (DrawItem& item : from.items) {
    std::visit(
        [&](auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, DotBatch>) {
            for (Dot& dot : v.dots) dot.p += d;
          } else if constexpr (std::is_same_v<T, Polyline>) {
            for (Vec2f& q : v.points) q += d;
          } else if constexpr (std::is_same_v<T, Rect>) {
            v.p0 += d, v.p1 += d;
          } else {
            v.p += d;
          }
        },
        item);
    into.items.push_back(std::move(item));
  }
}

// The still, and with --histogram a chi-square test of the stage's warp at the still's
// parameters: its histogram and the integrated pdf drawn to the right, 2 heights wide.
DrawList StillWithHistogram(const Scene& single, const StageCache& cache, int k,
                            const FrameSize& size, std::optional<ChiSquareResult>* verdict) {
  Composer composer(cache, size.width, size.height);
  DrawList list = composer.still(0, k);
  if (!verdict) return list;
  // The serve page's test and picture of the same still
  serve::ViewQuery query;
  query.stage = k;
  serve::ViewedStage viewed = serve::StageOfView(single, query);
  serve::StageStats stats = serve::TestStage(*viewed.data->warp, viewed.params);
  *verdict = stats.result;
  int hist_width = 2 * size.height;
  DrawList side = serve::HistogramDrawList(viewed, stats, hist_width, size.height);
  // A 1 px divider, so the two pictures read as two
  list.items.emplace_back(
      Rect{Vec2f(static_cast<float>(size.width), 0.0f),
           Vec2f(static_cast<float>(size.width) + 1.0f, static_cast<float>(size.height)),
           Rgba{0.25f, 0.27f, 0.31f, 1}});
  AppendShifted(list, std::move(side), static_cast<float>(size.width));
  list.width = size.width + hist_width;
  return list;
}

// Draws stage k of the scene's only panel into still, and its points into csv when given;
// returns the picture's width.
int Draw(const Scene& single, std::shared_ptr<const LabelBook> labels, int k, const FrameSize& size,
         const std::string& ext, TempOutput& still, TempOutput* csv,
         std::optional<ChiSquareResult>* verdict) {
  const Stage& stage = single.panels[0].stages[k];
  StageCache cache(single);
  cache.set_labels(std::move(labels));
  DrawList list = StillWithHistogram(single, cache, k, size, verdict);
  if (ext == ".svg") {
    still.Write(ToSvg(list));
  } else {
    Rasterizer rasterizer;
    try {
      WritePng(rasterizer.draw(list), still.temp_path());
    } catch (const std::runtime_error& e) {
      // Cairo's reason without the temporary's name, which the user never sees
      std::string reason = e.what();
      std::size_t colon = reason.rfind(": ");
      throw UserError(fmt::format("{}: cannot write the PNG: {} (is the disk full?)", still.path(),
                                  colon == std::string::npos ? reason : reason.substr(colon + 2)));
    }
  }
  if (csv) {
    // The CSV holds the stage's samples at its final parameters, in the warp's own domain
    const std::vector<Vec3>& x = cache.samples(0, k);
    std::vector<Vec3> live;
    const WarpParams params =
        stage.tracks.empty() ? stage.params : StillParams(single.panels[0].stages, k);
    if (!stage.tracks.empty()) live = SampleStage(stage, params, cache.points());
    csv->Write(PointsCsv(cache, stage, params, live.empty() ? x : live));
  }
  return list.width;
}

int Run(const StageOptions& o) {
  Scene scene = LoadSceneFromOptions(o.scene);
  if (o.panel < 1 || o.panel > static_cast<int>(scene.panels.size()))
    throw UserError(
        fmt::format("--panel {}: the scene has panels 1 to {}", o.panel, scene.panels.size()));
  // The still shows the chosen panel alone, filling the frame
  Scene single = scene;
  single.panels = {scene.panels[o.panel - 1]};
  int k = StageIndex(single.panels[0], o.stage);
  const Stage& stage = single.panels[0].stages[k];
  FrameSize size = ResolveFrameSize(o.frame);
  std::string output =
      o.output.empty() ? fmt::format("{}_stage{}.png", scene.name, k + 1) : o.output;
  std::string ext = std::filesystem::path(output).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw UserError(fmt::format("-o {}: a still is .png or .svg", output));
  CheckMemory(single, size, 1, false, o.scene.allow_huge);
  std::shared_ptr<const LabelBook> labels = TypesetSceneLabels(single, o.scene);

  // Both outputs are checked before drawing and appear together, or neither does
  InstallInterruptHandlers();
  RemoveStaleTemporaries(output);
  TempOutput still(output);
  std::optional<TempOutput> csv;
  if (!o.points.empty()) csv.emplace(o.points);
  std::optional<ChiSquareResult> verdict;
  int width = 0;
  try {
    width = Draw(single, labels, k, size, ext, still, csv ? &*csv : nullptr,
                 o.histogram ? &verdict : nullptr);
  } catch (const std::bad_alloc&) {
    throw UserError(fmt::format("out of memory (the estimate was {:.1f} GB)",
                                EstimateMemory(single, size, 1, false) / 1e9));
  }
  ThrowIfInterrupted();
  still.Commit();
  if (csv) csv->Commit();
  std::string also = csv ? fmt::format(" and {} ({} points)", o.points, single.count) : "";
  if (verdict) {
    const ChiSquareResult& r = *verdict;
    bool expected = r.passed != stage.warp->expected_to_fail_check();
    also += fmt::format("; chi-square {:.1f} on {} dof, p = {:.3g}: {}{}", r.statistic, r.dof,
                        r.p_value, r.passed ? "pass" : "FAIL", expected ? "" : " (unexpected)");
  }
  fmt::print(stderr, "wrote {}: stage {} ({}), {}x{}{}\n", output, k + 1, stage.warp->name(), width,
             size.height, also);
  return 0;
}

}  // namespace

void AddStageCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<StageOptions>();
  CLI::App* cmd = root.add_subcommand(
      "stage", "draw one stage of a scene as a still (PNG or SVG) and write its points");
  AddSceneOptions(*cmd, o->scene, true);
  AddFrameOptions(*cmd, o->frame, "final");
  cmd->add_option("--stage", o->stage, "stage number (from 1) or the name of its warp")->required();
  cmd->add_option("--panel", o->panel, "panel number (from 1) for scenes with panels")
      ->capture_default_str();
  cmd->add_option("-o,--output", o->output,
                  "the still: .png or .svg (default <scene>_stage<K>.png)");
  cmd->add_option("--points", o->points,
                  "write the stage's points as CSV: id,u1,u2[,u3,u4],x,y[,z]")
      ->type_name("OUT.csv");
  cmd->add_flag("--histogram", o->histogram,
                "beside the still, a chi-square test of the stage's warp: the histogram of "
                "independent samples "
                "and the pdf integrated over each cell, on one colour scale");
  cmd->callback([o, &run] { run = [o] { return Run(*o); }; });
}

}  // namespace warpreel
