// Bench section 9: what a frame of each built-in scene costs us, apart from the encoder: composing
// (embedding, moving, depth-sorting and projecting the points), drawing (outlines, labels, dots)
// and converting to yuv420p, on one thread, over a 4 s stretch of each scene at 10k points and
// 1080p60. A held frame is the previous one again (not drawn), as in a render.
#include <fmt/format.h>

#include <algorithm>

#include "bench/bench.h"
#include "encode/encoder.h"
#include "render/compose.h"
#include "render/dot_blit.h"
#include "render/labels.h"
#include "render/raster.h"
#include "scene/builtin.h"
#include "scene/load.h"

namespace warpreel::bench {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

}  // namespace

Table FrameTable(const Context& context) {
  Table table;
  table.id = "frames";
  table.title = "9. A frame's own cost per built-in scene: 10k points, 1920x1080, frames 0-239";
  table.columns = {"scene",   "3D",         "drawn",    "compose ms",
                   "draw ms", "convert ms", "frame ms", "of it dots ms"};
  constexpr int kWidth = 1920, kHeight = 1080, kFps = 60;
  const int frames = context.quick ? 60 : 240;
  ScratchDir scratch;
  EncodeSettings settings;
  settings.width = kWidth, settings.height = kHeight, settings.fps = kFps;
  for (const BuiltinScene& builtin : BuiltinScenes()) {
    const std::string name(builtin.name);
    const Scene scene = LoadScene(name, {"points.count=10000"});
    StageCache cache(scene);
    cache.set_labels(std::make_shared<const LabelBook>(TypesetLabels(scene, MathMode::Tex)));
    Composer composer(cache, kWidth, kHeight);
    // The y4m writer's converter is the MP4 one (yuv420p, damaged tiles only); nothing is written
    std::unique_ptr<VideoEncoder> sink =
        VideoEncoder::Open(scratch.file(name + ".y4m"), VideoFormat::Y4m, settings);
    std::unique_ptr<FrameConverter> converter = sink->make_converter(0);
    Rasterizer rasterizer;
    rasterizer.draw(composer.frame(0));  // fonts, sprites and masks, as a render's first frame
    std::vector<double> compose, draw, convert, total;
    bool spatial = false;
    for (const Panel& panel : scene.panels)
      for (const Stage& stage : panel.stages)
        spatial = spatial || (stage.warp && IsSpatial(stage.warp->domain()));
    std::vector<PanelTime> previous;
    for (int f = 0; f < frames; ++f) {
      std::vector<PanelTime> times = composer.times(double(f) / kFps);
      if (f > 0 && times == previous) continue;
      previous = times;
      auto t0 = std::chrono::steady_clock::now();
      const DrawList list = composer.draw(times);
      const double c = SecondsSince(t0);
      auto t1 = std::chrono::steady_clock::now();
      const Image& image = rasterizer.draw(list);
      const double d = SecondsSince(t1);
      auto t2 = std::chrono::steady_clock::now();
      PreparedFrame prepared = converter->convert(
          {image.pixels.data(), image.stride, image.width, image.height, &image.damage});
      const double v = SecondsSince(t2);
      compose.push_back(c), draw.push_back(d), convert.push_back(v), total.push_back(c + d + v);
    }
    // The dots alone: the frame of the stretch's middle, its dot batches blitted onto it again
    const DrawList middle = composer.frame(double(frames / 2) / kFps);
    Image image = rasterizer.draw(middle);
    DotSprites sprites;
    const double dots = BestOf(context.quick ? 3 : 10, [&] {
      for (const DrawItem& item : middle.items)
        if (const auto* batch = std::get_if<DotBatch>(&item)) BlitDots(*batch, image, sprites);
    });
    table.rows.push_back(
        {Label(name), Label(spatial ? "yes" : "no"),
         Label(fmt::format("{}/{}", total.size(), frames)), Number(Median(compose) * 1e3, "{:.2f}"),
         Number(Median(draw) * 1e3, "{:.2f}"), Number(Median(convert) * 1e3, "{:.2f}"),
         Number(Median(total) * 1e3, "{:.2f}"), Number(dots * 1e3, "{:.2f}")});
  }
  table.notes = {
      "Medians over the drawn frames (a frame whose picture equals the previous one's is not "
      "drawn, as in a render), one thread, no encoder beside it: beside x264 the same work "
      "costs more (shared caches and memory bandwidth).",
      "compose: the scene's items for the frame (points embedded, moved, depth-sorted and "
      "projected); draw: background, outlines, labels and dots into the ARGB surface; convert: "
      "to yuv420p, the damaged tiles only. 'of it dots': the middle frame's dots blitted again, "
      "best of several."};
  return table;
}

}  // namespace warpreel::bench
