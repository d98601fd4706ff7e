// Bench section 7: what typeset labels cost (issue 19): the scene's one TeX run on a cold cache,
// the cache on a second run, and a frame's drawing with its labels typeset against as text.
#include <fmt/format.h>

#include "bench/bench.h"
#include "render/compose.h"
#include "render/labels.h"
#include "render/raster.h"
#include "render/svg.h"
#include "scene/load.h"

namespace warpreel::bench {
namespace {

/// The typesetting of scene's labels into a cache folder that starts empty (cold) or as the
/// last run left it (warm), in seconds, with the processes started.
struct Typesetting {
  double seconds = 0;
  int processes = 0;
};

Typesetting Typeset(const Scene& scene, const std::string& cache_folder) {
  tex::TypesetOptions options;
  options.cache_folder = cache_folder;
  tex::TypesetCounts counts;
  const auto start = std::chrono::steady_clock::now();
  TypesetLabels(scene, MathMode::Tex, options, &counts);
  return {SecondsSince(start), counts.processes};
}

}  // namespace

Table MathTable(const Context& context) {
  Table table;
  table.id = "math";
  table.title = "7. Typeset labels (issue 19): the teaser's 7 formulas";
  table.columns = {"what", "measured", "unit", "target", "met"};
  const Scene scene = LoadScene("cosine_hemisphere", {});
  const int runs = context.quick ? 1 : 3;

  // Cold: each run in a cache folder of its own, so each runs latex and dvisvgm
  std::vector<double> cold;
  int cold_processes = 0;
  ScratchDir scratch;
  for (int i = 0; i < runs; ++i) {
    const Typesetting t = Typeset(scene, scratch.file(fmt::format("cold{}", i)));
    cold.push_back(t.seconds), cold_processes = t.processes;
  }
  std::sort(cold.begin(), cold.end());
  const double cold_s = cold[cold.size() / 2];
  table.rows.push_back({Label(fmt::format("first render: typesetting, cold cache ({} processes: "
                                          "2 version queries, latex, dvisvgm)",
                                          cold_processes)),
                        Number(cold_s, "{:.2f}"), Label("s"), Label("≤ 1"),
                        Label(cold_s <= 1 ? "yes" : "NO")});
  Typesetting warm;
  const double warm_s =
      BestOf(context.quick ? 5 : 20, [&] { warm = Typeset(scene, scratch.file("cold0")); });
  table.rows.push_back(
      {Label(fmt::format("second render: the same from the cache ({} processes)", warm.processes)),
       Number(warm_s * 1e3, "{:.2f}"), Label("ms"), Label("no TeX run"),
       Label(warm.processes == 0 ? "yes" : "NO")});

  // A frame of the cosine-weighted stage's hold, its label typeset against drawn as its source
  tex::TypesetOptions options;
  options.cache_folder = scratch.file("cold0");
  StageCache typeset_cache(scene), plain_cache(scene);
  typeset_cache.set_labels(
      std::make_shared<const LabelBook>(TypesetLabels(scene, MathMode::Tex, options)));
  const int repeats = context.quick ? 10 : 50;
  for (const auto& [name, width, height] :
       {std::tuple{"1080p", 1920, 1080}, std::tuple{"4k", 3840, 2160}}) {
    const DrawList typeset = Composer(typeset_cache, width, height).frame(8.0);
    const DrawList plain = Composer(plain_cache, width, height).frame(8.0);
    Rasterizer rasterizer;
    rasterizer.draw(typeset), rasterizer.draw(plain);  // fonts and sprites loaded
    const double t = BestOf(repeats, [&] { rasterizer.draw(typeset); });
    const double p = BestOf(repeats, [&] { rasterizer.draw(plain); });
    table.rows.push_back(
        {Label(fmt::format("a {} frame, labels typeset (as text: {:.2f} ms)", name, p * 1e3)),
         Number(t * 1e3, "{:.2f}"), Label("ms"), Label("—"), None()});
    table.rows.push_back({Label(fmt::format("  typeset labels' own cost per {} frame", name)),
                          Number((t - p) * 1e3, "{:.3f}"), Label("ms"), Label("—"), None()});
  }
  const DrawList frame = Composer(typeset_cache, 1920, 1080).frame(8.0);
  std::string svg;
  const double svg_s = BestOf(repeats, [&] { svg = ToSvg(frame); });
  table.rows.push_back({Label("that 1080p frame as SVG, the formulas as <path>s"),
                        Number(svg_s * 1e3, "{:.2f}"), Label("ms"), Label("—"), None()});

  // The whole render, warm cache, against the same with --math plain (no outlines)
  const std::vector<std::string> render = {SelfPath(), "render", "cosine_hemisphere",   "--quality",
                                           "draft",    "-o",     scratch.file("t.mp4"), "--quiet"};
  std::vector<std::string> plain_render = render;
  plain_render.push_back("--math=plain");
  Succeeds(render);  // the user's cache holds the teaser's formulas from here on
  const std::vector<Timed> timed =
      InterleavedMedians(context.quick ? 3 : 7, {render, plain_render});
  const double ratio = timed[0].seconds / timed[1].seconds;
  table.rows.push_back({Label(fmt::format("teaser, draft, warm cache: typeset / --math plain "
                                          "({:.2f} s / {:.2f} s)",
                                          timed[0].seconds, timed[1].seconds)),
                        Number(ratio, "{:.3f}"), Label("x"), Label("≤ 1.05"),
                        Label(timed[0].ok && timed[1].ok && ratio <= 1.05 ? "yes" : "NO")});
  table.notes = {fmt::format(
      "Typesetting in process: the median of {} cold runs, each into an empty cache folder; the "
      "warm row and the frames best of {} and {}. The renders: medians of interleaved rounds.",
      runs, context.quick ? 5 : 20, repeats)};
  return table;
}

}  // namespace warpreel::bench
