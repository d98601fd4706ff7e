// Bench section 5: the drawing targets, each measured here: 10k dots blitted into a
// 1080p frame, that frame as SVG, a still of 10k points and a GIF as whole processes.
#include <fmt/format.h>

#include "bench/bench.h"
#include "render/compose.h"
#include "render/dot_blit.h"
#include "render/raster.h"
#include "render/svg.h"
#include "scene/load.h"

namespace warpreel::bench {
namespace {

Cell Verdict(bool met) {
  return Label(met ? "yes" : "NO");
}

}  // namespace

Table TargetTable(const Context& context) {
  Table table;
  table.id = "targets";
  table.title = "5. Drawing targets (issue 5)";
  table.columns = {"what", "measured", "unit", "target", "met"};
  const int repeats = context.quick ? 5 : 20;

  // The teaser's uniform hemisphere halfway into its move, with 10k points: real radii and rims
  Scene scene = LoadScene("cosine_hemisphere", {"points.count=10000"});
  StageCache cache(scene);
  Composer composer(cache, 1920, 1080);
  const DrawList list = composer.frame(2.0);
  const DotBatch* dots = nullptr;
  for (const DrawItem& item : list.items)
    if (const auto* batch = std::get_if<DotBatch>(&item);
        batch && (!dots || batch->dots.size() > dots->dots.size()))
      dots = batch;

  Rasterizer rasterizer;
  Image image = rasterizer.draw(list);  // warms the sprite cache, as the first frames of a video do
  DotSprites sprites;
  BlitDots(*dots, image, sprites);
  const double blit = BestOf(repeats, [&] { BlitDots(*dots, image, sprites); });
  table.rows.push_back(
      {Label(fmt::format("blit {} anti-aliased dots into 1920x1080", dots->dots.size())),
       Number(blit * 1e3, "{:.2f}"), Label("ms"), Label("≤ 5"), Verdict(blit * 1e3 <= 5)});
  const double frame = BestOf(repeats, [&] { rasterizer.draw(list); });
  table.rows.push_back({Label("the whole frame: background, outlines, labels, dots"),
                        Number(frame * 1e3, "{:.2f}"), Label("ms"), Label("—"), None()});
  std::string svg;
  const double svg_s = BestOf(repeats, [&] { svg = ToSvg(list); });
  table.rows.push_back({Label("the same frame as SVG"), Number(svg_s * 1e3, "{:.2f}"), Label("ms"),
                        Label("≤ 10"), Verdict(svg_s * 1e3 <= 10)});
  table.rows.push_back({Label("its size"), Number(double(svg.size()) / 1e3, "{:.0f}"), Label("kB"),
                        Label("≤ 1000"), Verdict(svg.size() <= 1'000'000)});

  ScratchDir scratch;
  const Timed still = MedianRun(context.quick ? 3 : 7,
                                {SelfPath(), "stage", "cosine_hemisphere", "--stage", "3", "--set",
                                 "points.count=10000", "-o", scratch.file("still.png")});
  table.rows.push_back({Label("warpreel stage: 10k points, 1080p PNG, whole process"),
                        still.ok ? Number(still.seconds * 1e3, "{:.0f}") : Label("failed"),
                        Label("ms"), Label("≤ 100"), Verdict(still.ok && still.seconds <= 0.1)});
  const std::string reference = FindBenchFile("reference.toml");
  if (!reference.empty()) {
    const Timed gif =
        MedianRun(context.quick ? 1 : 3, {SelfPath(), "render", reference, "--quality", "draft",
                                          "-o", scratch.file("ref.gif"), "--quiet"});
    table.rows.push_back({Label("GIF of the reference scene, 480p15 4 s, whole process"),
                          gif.ok ? Number(gif.seconds, "{:.2f}") : Label("failed"), Label("s"),
                          Label("≤ 3"), Verdict(gif.ok && gif.seconds <= 3)});
    table.rows.push_back({Label("its peak memory"), Number(gif.peak_mb, "{:.0f}"), Label("MB"),
                          Label("bounded"), None()});
  }
  table.notes = {fmt::format(
      "In-process rows: best of {} on one thread. Whole processes: median wall time, peak "
      "resident memory (VmHWM) read every 5 ms for 0.25 s, then every 50 ms.",
      repeats)};
  return table;
}

}  // namespace warpreel::bench
