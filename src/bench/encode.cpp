// Bench section 4: encoder settings on the same frames. The frames are drawn once and kept, so
// each row times the encoder alone (conversion to YUV included, as a render pays it).
#include <fmt/format.h>
#include <cmath>
#include <cstring>

#include "bench/bench.h"
#include "encode/compare.h"
#include "encode/encoder.h"
#include "render/compose.h"
#include "render/raster.h"
#include "scene/load.h"

namespace warpreel::bench {
namespace {

struct Setting {
  VideoFormat format;
  int crf;
  const char* preset;
  bool yuv444;
};

/// PSNR in RGB of a decoded video against the frames it was made from: what a viewer sees,
/// fair to 4:4:4 and 4:2:0 alike.
double RgbPsnr(const std::string& path, const std::vector<Image>& frames) {
  VideoReader reader(path, true);
  DecodedFrame decoded;
  double sse = 0, samples = 0;
  for (const Image& image : frames) {
    if (!reader.next(decoded)) return std::nan("");
    const std::vector<std::uint8_t>& rgb = decoded.planes[0];
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        std::uint32_t argb;
        std::memcpy(&argb, image.pixels.data() + std::size_t(y) * image.stride + 4 * x, 4);
        const std::uint8_t* p = rgb.data() + (std::size_t(y) * image.width + x) * 3;
        const int dr = int((argb >> 16) & 255) - p[0], dg = int((argb >> 8) & 255) - p[1],
                  db = int(argb & 255) - p[2];
        sse += double(dr * dr + dg * dg + db * db);
      }
    samples += 3.0 * image.width * image.height;
  }
  return PsnrFromMse(sse / samples);
}

}  // namespace

Table EncoderTable(const Context& context) {
  Table table;
  table.id = "encoders";
  table.title = "4. Encoder settings: the teaser at 854x480 15 fps, the same frames for every row";
  table.columns = {"codec", "crf", "preset",      "chroma",     "encode ms/frame",
                   "fps",   "kB",  "PSNR YUV dB", "PSNR RGB dB"};
  const int fps = 15, width = 854, height = 480;
  const int frames = context.quick ? 30 : 60;
  const int first = fps;  // from the start of the first move

  Scene scene = LoadScene("cosine_hemisphere");
  StageCache cache(scene);
  Composer composer(cache, width, height);
  Rasterizer rasterizer;
  std::vector<Image> images;
  for (int f = first; f < first + frames; ++f)
    images.push_back(rasterizer.draw(composer.frame(double(f) / fps)));

  ScratchDir scratch;
  EncodeSettings base;
  base.width = width, base.height = height, base.fps = fps;
  auto encode = [&](VideoFormat format, const EncodeSettings& settings, const std::string& path) {
    std::unique_ptr<VideoEncoder> encoder = VideoEncoder::Open(path, format, settings);
    std::unique_ptr<FrameConverter> convert = encoder->make_converter(0);
    for (const Image& image : images)
      encoder->write(
          convert->convert({image.pixels.data(), image.stride, image.width, image.height}), 0);
    encoder->end_pass(0);
  };
  const std::string y4m = scratch.file("lossless.y4m");
  encode(VideoFormat::Y4m, base, y4m);

  std::vector<Setting> settings;
  const std::vector<int> crfs =
      context.quick ? std::vector<int>{23, 28} : std::vector<int>{18, 23, 28};
  const std::vector<const char*> presets =
      context.quick ? std::vector<const char*>{"ultrafast", "veryfast", "medium"}
                    : std::vector<const char*>{"ultrafast", "veryfast", "medium", "slow"};
  for (int crf : crfs)
    for (const char* preset : presets) settings.push_back({VideoFormat::Mp4, crf, preset, false});
  settings.push_back({VideoFormat::Webm, 32, "medium", false});
  settings.push_back({VideoFormat::Webm, 32, "medium", true});

  int index = 0;
  for (const Setting& s : settings) {
    EncodeSettings e = base;
    e.crf = s.crf, e.preset = s.preset, e.yuv444 = s.yuv444;
    const std::string path = scratch.file(fmt::format("{}.{}", index++, VideoFormatName(s.format)));
    const double seconds = BestOf(1, [&] { encode(s.format, e, path); });
    const double yuv_psnr = s.yuv444 ? std::nan("") : CompareVideos(y4m, path).psnr;
    table.rows.push_back(
        {Label(s.format == VideoFormat::Mp4 ? "H.264" : "VP9"), Number(s.crf, "{:.0f}"),
         Label(s.format == VideoFormat::Mp4 ? s.preset : "cpu-used 3"),
         Label(s.yuv444 ? "4:4:4" : "4:2:0"), Number(seconds / frames * 1e3, "{:.1f}"),
         Number(frames / seconds, "{:.0f}"), Number(FileBytes(path) / 1e3, "{:.0f}"),
         s.yuv444 ? None() : Number(yuv_psnr, "{:.2f}"), Number(RgbPsnr(path, images), "{:.2f}")});
  }
  table.notes = {fmt::format("{} frames ({:.0f} s) from the first move; encode = conversion to YUV "
                             "+ encoder + flush, {} encoder threads; VP9's preset maps medium to "
                             "cpu-used 3.",
                             frames, double(frames) / fps, kEncoderThreads),
                 "PSNR YUV: against our lossless yuv420p frames (none for 4:4:4, which has more "
                 "chroma than they do); PSNR RGB: "
                 "the decoded video as a player converts it, against the frames we drew."};
  return table;
}

}  // namespace warpreel::bench
