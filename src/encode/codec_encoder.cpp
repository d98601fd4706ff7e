// H.264/MP4 and VP9/WebM: the frames are converted to YUV on the workers and encoded here.
#include <algorithm>
#include <array>

#include <fmt/format.h>

#include "encode/convert.h"
#include "encode/formats.h"
#include "encode/muxer.h"

namespace warpreel {
namespace {

// x264's presets, fastest first. VP9 has none; a preset's position picks libvpx's cpu-used,
// ultrafast 8 down to veryslow (and placebo) 0. In libvpx 1.12's "good" deadline, 0 is slowest
// and best and speeds above 5 gain little: at 854x480, cpu-used 8..3 ran at 22-25 fps, 1 at 15,
// 0 at 7 (two threads). medium is 3.
constexpr std::array<std::string_view, 10> kPresets = {
    "ultrafast", "superfast", "veryfast", "faster",   "fast",
    "medium",    "slow",      "slower",   "veryslow", "placebo"};

/// The preset's position in kPresets; rejects unknown names before x264 does, with the list.
int PresetIndex(std::string_view preset) {
  for (std::size_t i = 0; i < kPresets.size(); ++i)
    if (kPresets[i] == preset) return static_cast<int>(i);
  throw EncodeError(fmt::format(
      "unknown preset '{}'; expected ultrafast, superfast, veryfast, faster, fast, medium, slow, "
      "slower, veryslow or placebo",
      preset));
}

class CodecEncoder final : public VideoEncoder {
 public:
  explicit CodecEncoder(const StreamSpec& spec) : muxer_(spec), spec_(spec) {}

  std::unique_ptr<FrameConverter> make_converter(int) const override {
    return MakeYuvConverter(spec_.width, spec_.height, spec_.pix_fmt);
  }

  void write(PreparedFrame frame, int) override {
    AVFrame* f = FrameOf(frame);
    if (!f || f->format != spec_.pix_fmt)
      throw EncodeError("frame was not prepared by this encoder's converter");
    muxer_.Send(f);
  }

  void end_pass(int) override { muxer_.Finish(); }

 private:
  StreamMuxer muxer_;
  StreamSpec spec_;
};

StreamSpec H264Spec(const std::string& path, const EncodeSettings& settings) {
  CheckEvenSize(settings.width, settings.height, "MP4 (H.264, yuv420p)");
  PresetIndex(settings.preset);
  StreamSpec spec{.path = path,
                  .muxer = "mp4",
                  .encoder = "libx264",
                  .pix_fmt = AV_PIX_FMT_YUV420P,
                  .width = settings.width,
                  .height = settings.height,
                  .fps = settings.fps};
  spec.configure = [settings](AVCodecContext* codec) {
    TagBt709(codec);
    codec->thread_count = kEncoderThreads;
    av::SetOption(codec, "preset", settings.preset);
    av::SetOption(codec, "crf", std::int64_t{settings.crf < 0 ? 23 : settings.crf});
    if (settings.lookahead >= 0)
      av::SetOption(codec, "rc-lookahead", std::int64_t{settings.lookahead});
    // x264's own threaded lookahead stays on, as in ffmpeg: its frame-type decisions wait for a
    // full window (x264 is deterministic by default), so the bytes do not depend on how fast
    // frames arrive; ffmpeg fed at 0.2x to 1x speed and 24 of our renders at 1-3 threads on a
    // loaded machine all gave identical files.
  };
  // The index before the media, so a browser can start playing before the download ends.
  spec.configure_muxer = [](AVFormatContext* muxer) {
    av::SetOption(muxer->priv_data, "movflags", "+faststart");
  };
  return spec;
}

StreamSpec Vp9Spec(const std::string& path, const EncodeSettings& settings) {
  const AVPixelFormat pix_fmt = settings.yuv444 ? AV_PIX_FMT_YUV444P : AV_PIX_FMT_YUV420P;
  if (!settings.yuv444) CheckEvenSize(settings.width, settings.height, "WebM (VP9, yuv420p)");
  const int cpu_used = std::max(0, 8 - PresetIndex(settings.preset));
  StreamSpec spec{.path = path,
                  .muxer = "webm",
                  .encoder = "libvpx-vp9",
                  .pix_fmt = pix_fmt,
                  .width = settings.width,
                  .height = settings.height,
                  .fps = settings.fps};
  spec.configure = [settings, cpu_used](AVCodecContext* codec) {
    TagBt709(codec);
    codec->thread_count = kEncoderThreads;
    codec->bit_rate = 0;  // with crf: constant quality, no bitrate cap
    av::SetOption(codec, "crf", std::int64_t{settings.crf < 0 ? 32 : settings.crf});
    av::SetOption(codec, "cpu-used", std::int64_t{cpu_used});
    av::SetOption(codec, "row-mt", std::int64_t{1});
  };
  return spec;
}

}  // namespace

std::unique_ptr<VideoEncoder> OpenCodecEncoder(const std::string& path, VideoFormat format,
                                               const EncodeSettings& settings) {
  const StreamSpec spec =
      format == VideoFormat::Mp4 ? H264Spec(path, settings) : Vp9Spec(path, settings);
  return std::make_unique<CodecEncoder>(spec);
}

}  // namespace warpreel
