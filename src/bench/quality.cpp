// Bench section 3: the quality presets. Each renders the same stretch of the teaser's first move;
// render and encode are timed apart, and the encode is compared with our own lossless frames.
#include <fmt/format.h>
#include <cmath>

#include "anim/timeline.h"
#include "bench/bench.h"
#include "encode/compare.h"
#include "encode/encoder.h"
#include "render/compose.h"
#include "render/raster.h"
#include "scene/load.h"

namespace warpreel::bench {
namespace {

struct Preset {
  const char* name;
  int width, height, fps;
};

// As INTERFACE.md's presets (Manim's).
constexpr Preset kPresets[] = {{"draft", 854, 480, 15},
                               {"preview", 1280, 720, 30},
                               {"final", 1920, 1080, 60},
                               {"4k", 3840, 2160, 60}};

// Where the clips start: half a second into the teaser's first move, where every dot moves.
constexpr double kClipStart = 1.5;

}  // namespace

Table QualityTable(const Context& context) {
  Table table;
  table.id = "presets";
  table.title =
      "3. Quality presets: the teaser's first move, H.264 crf 23 preset medium (the defaults)";
  table.columns = {"preset",          "size", "fps",    "frames",  "render ms/frame",
                   "encode ms/frame", "kB",   "Mbit/s", "PSNR dB", "PSNR Y dB"};
  ScratchDir scratch;
  Scene scene = LoadScene("cosine_hemisphere");
  StageCache cache(scene);
  for (const Preset& preset : kPresets) {
    // Quick: a few frames each; full: two seconds of video
    const int frames = context.quick ? 8 : 2 * preset.fps;
    const int first = static_cast<int>(std::lround(kClipStart * preset.fps));
    EncodeSettings settings;
    settings.width = preset.width, settings.height = preset.height, settings.fps = preset.fps;
    const std::string mp4 = scratch.file(fmt::format("{}.mp4", preset.name));
    const std::string y4m = scratch.file(fmt::format("{}.y4m", preset.name));
    std::unique_ptr<VideoEncoder> encoder = VideoEncoder::Open(mp4, VideoFormat::Mp4, settings);
    std::unique_ptr<VideoEncoder> lossless = VideoEncoder::Open(y4m, VideoFormat::Y4m, settings);
    std::unique_ptr<FrameConverter> convert = encoder->make_converter(0);
    std::unique_ptr<FrameConverter> convert_lossless = lossless->make_converter(0);

    Composer composer(cache, preset.width, preset.height);
    Rasterizer rasterizer;
    double render_s = 0, encode_s = 0;
    for (int f = first; f < first + frames; ++f) {
      auto t0 = std::chrono::steady_clock::now();
      const Image& image = rasterizer.draw(composer.frame(static_cast<double>(f) / preset.fps));
      const FrameView view{image.pixels.data(), image.stride, image.width, image.height};
      PreparedFrame prepared = convert->convert(view);
      render_s += SecondsSince(t0);
      lossless->write(convert_lossless->convert(view), 0);
      auto t1 = std::chrono::steady_clock::now();
      encoder->write(std::move(prepared), 0);
      encode_s += SecondsSince(t1);
    }
    auto t2 = std::chrono::steady_clock::now();
    encoder->end_pass(0);  // the frames x264 still holds for its lookahead are encoded here
    encode_s += SecondsSince(t2);
    lossless->end_pass(0);
    encoder.reset();
    lossless.reset();

    const VideoComparison c = CompareVideos(y4m, mp4);
    const double bytes = FileBytes(mp4);
    table.rows.push_back({Label(preset.name),
                          Label(fmt::format("{}x{}", preset.width, preset.height)),
                          Number(preset.fps, "{:.0f}"), Number(frames, "{:.0f}"),
                          Number(render_s / frames * 1e3, "{:.1f}"),
                          Number(encode_s / frames * 1e3, "{:.1f}"), Number(bytes / 1e3, "{:.0f}"),
                          Number(bytes * 8 / (double(frames) / preset.fps) / 1e6, "{:.2f}"),
                          Number(c.psnr, "{:.2f}"), Number(c.psnr_y, "{:.2f}")});
  }
  table.notes = {
      fmt::format("render: compose + rasterise + convert to yuv420p on one thread; encode: x264 "
                  "(its own {} threads), the flush of its lookahead included.",
                  kEncoderThreads),
      "PSNR: the decoded H.264 against our lossless yuv420p frames (the same conversion, written "
      "as y4m), over all "
      "Y, U and V samples; Mbit/s is the clip's size over its duration.",
      context.quick ? "--quick: 8 frames per preset, so x264's start and flush weigh more than in "
                      "a long render."
                    : "Two seconds of video per preset."};
  return table;
}

}  // namespace warpreel::bench
