// GIF in two passes over the frames, the libavfilter way (palettegen, then paletteuse), without
// holding frames: pass 0 only adds each frame to palettegen's colour histogram, pass 1 maps each
// frame to the palette as it arrives and encodes it.
#include <array>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <utility>

#include <dlfcn.h>

#include <fmt/format.h>

extern "C" {
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavutil/macros.h>
#include <libavutil/pixdesc.h>
}

#include "encode/convert.h"
#include "encode/formats.h"
#include "encode/libav.h"
#include "encode/muxer.h"

namespace warpreel {
namespace {

// libavfilter is loaded by the first GIF, not with the module: its own 70-odd libraries were a
// third of loading the module (~30 of ~90 ms of one core) at the start of every MP4 render.
struct AvFilter {
  decltype(&avfilter_graph_alloc) graph_alloc = nullptr;
  decltype(&avfilter_graph_free) graph_free = nullptr;
  decltype(&avfilter_graph_config) graph_config = nullptr;
  decltype(&avfilter_graph_create_filter) graph_create_filter = nullptr;
  decltype(&avfilter_get_by_name) get_by_name = nullptr;
  decltype(&avfilter_link) link = nullptr;
  decltype(&av_buffersrc_add_frame_flags) buffersrc_add_frame_flags = nullptr;
  decltype(&av_buffersink_get_frame) buffersink_get_frame = nullptr;
};

const AvFilter& Filters() {
  static AvFilter f;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    // The library this module was compiled against: the soname carries the major version
    const char* soname = "libavfilter.so." AV_STRINGIFY(LIBAVFILTER_VERSION_MAJOR);
    void* handle = dlopen(soname, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      failure = fmt::format("writing a GIF needs {}: {}", soname, dlerror());
      return;
    }
    bool found = true;
    const auto bind = [&](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(handle, name));
      if (!fn) {
        found = false;
        if (failure.empty()) failure = fmt::format("{} has no {}", soname, name);
      }
    };
    bind(f.graph_alloc, "avfilter_graph_alloc");
    bind(f.graph_free, "avfilter_graph_free");
    bind(f.graph_config, "avfilter_graph_config");
    bind(f.graph_create_filter, "avfilter_graph_create_filter");
    bind(f.get_by_name, "avfilter_get_by_name");
    bind(f.link, "avfilter_link");
    bind(f.buffersrc_add_frame_flags, "av_buffersrc_add_frame_flags");
    bind(f.buffersink_get_frame, "av_buffersink_get_frame");
    if (!found) f = AvFilter{};
  });
  if (!f.graph_alloc) throw EncodeError(failure);
  return f;
}

struct FilterGraphDeleter {
  void operator()(AVFilterGraph* g) const { Filters().graph_free(&g); }
};
using FilterGraphPtr = std::unique_ptr<AVFilterGraph, FilterGraphDeleter>;

// GIF stores each frame's delay in 1/100 s, and browsers play delays under 2/100 s as 1/10 s.
// The delays are exact where 100 / fps is an integer: fps 1, 2, 4, 5, 10, 20, 25 and 50. Other
// rates (15, 24, 30) get delays rounded per frame from exact timestamps (15 fps: 7, 6, 7, 7, 6,
// 7, ...), so they never drift and the total is within 1/200 s of frames / fps.
constexpr int kMaxGifFps = 50;

// "none" has no name in libavfilter 8's paletteuse, only its value 0.
constexpr std::array<std::string_view, 6> kDithers = {
    "none", "bayer", "heckbert", "floyd_steinberg", "sierra2", "sierra2_4a"};

std::string DitherOption(std::string_view dither) {
  for (std::size_t i = 0; i < kDithers.size(); ++i)
    if (kDithers[i] == dither) return std::to_string(i);
  throw EncodeError(fmt::format(
      "unknown GIF dither '{}'; expected none, bayer, heckbert, floyd_steinberg, sierra2 or "
      "sierra2_4a",
      dither));
}

AVFilterContext* AddFilter(AVFilterGraph* graph, const char* filter, const char* name,
                           const std::string& args) {
  AVFilterContext* context = nullptr;
  const AvFilter& f = Filters();
  av::Check(
      f.graph_create_filter(&context, f.get_by_name(filter), name, args.c_str(), nullptr, graph),
      fmt::format("setting up the GIF filter {}={}", filter, args));
  return context;
}

void Link(AVFilterContext* from, AVFilterContext* to, unsigned to_pad = 0) {
  av::Check(Filters().link(from, 0, to, to_pad), "linking the GIF filters");
}

/// A filter graph fed frames by buffer sources and read from one buffer sink.
struct Graph {
  FilterGraphPtr graph{Filters().graph_alloc()};
  AVFilterContext* frames = nullptr;   ///< our RGB frames go in here
  AVFilterContext* palette = nullptr;  ///< pass 1: the palette from pass 0
  AVFilterContext* sink = nullptr;
};

std::string SourceArgs(int width, int height, int fps) {
  return fmt::format("video_size={}x{}:pix_fmt={}:time_base=1/{}:pixel_aspect=1/1", width, height,
                     av_get_pix_fmt_name(AV_PIX_FMT_RGB32), fps);
}

void Configure(Graph& g) {
  g.graph->nb_threads = 1;  // neither filter is threaded; keep it so
  av::Check(Filters().graph_config(g.graph.get(), nullptr), "configuring the GIF filters");
}

void Push(AVFilterContext* source, AVFrame* frame) {
  // PUSH runs the graph now, so frames never queue up inside it.
  av::Check(Filters().buffersrc_add_frame_flags(source, frame, AV_BUFFERSRC_FLAG_PUSH),
            "filtering a GIF frame");
}

class GifEncoder final : public VideoEncoder {
 public:
  GifEncoder(const std::string& path, const EncodeSettings& settings)
      : settings_(settings),
        dither_(DitherOption(settings.gif_dither)),
        muxer_(StreamSpec{.path = path,
                          .muxer = "gif",
                          .encoder = "gif",
                          .pix_fmt = AV_PIX_FMT_PAL8,
                          .width = settings.width,
                          .height = settings.height,
                          .fps = settings.fps}),
        filtered_(av_frame_alloc()) {
    if (!filtered_) throw EncodeError("out of memory allocating a frame");
    if (!stats_.graph || !map_.graph) throw EncodeError("out of memory allocating a filter graph");
    // full: the palette is weighted by every pixel of every frame, so a still background keeps
    // its exact colours; moving points get what is left.
    stats_.frames = AddFilter(stats_.graph.get(), "buffer", "frames",
                              SourceArgs(settings.width, settings.height, settings.fps));
    AVFilterContext* palettegen = AddFilter(stats_.graph.get(), "palettegen", "palettegen",
                                            "max_colors=256:reserve_transparent=0:stats_mode=full");
    stats_.sink = AddFilter(stats_.graph.get(), "buffersink", "sink", "");
    Link(stats_.frames, palettegen);
    Link(palettegen, stats_.sink);
    Configure(stats_);
  }

  int passes() const override { return 2; }

  std::unique_ptr<FrameConverter> make_converter(int) const override {
    return MakeRgbConverter(settings_.width, settings_.height);
  }

  void write(PreparedFrame frame, int pass) override {
    CheckPass(pass);
    AVFrame* f = FrameOf(frame);
    if (!f || f->format != AV_PIX_FMT_RGB32)
      throw EncodeError("frame was not prepared by this encoder's converter");
    f->pts = frames_[pass]++;
    if (pass == 0) {
      Push(stats_.frames, f);
      return;
    }
    Push(map_.frames, f);
    Drain();
  }

  void end_pass(int pass) override {
    CheckPass(pass);
    if (frames_[pass] == 0) throw EncodeError("a GIF needs at least one frame");
    if (pass == 0) {
      StartMapping(BuildPalette());
      return;
    }
    if (frames_[1] != frames_[0])
      throw EncodeError(
          fmt::format("GIF pass 2 got {} frames, pass 1 got {}", frames_[1], frames_[0]));
    Push(map_.frames, nullptr);
    Drain();
    // The muxer writes a frame's delay when the next frame arrives; the last one's is set here
    // so that the total is round(frames * 100 / fps) centiseconds.
    const AVRational frame_time{1, settings_.fps},
        gif_time = muxer_.format()->streams[0]->time_base;
    const std::int64_t n = frames_[1];
    av::SetOption(
        muxer_.format()->priv_data, "final_delay",
        av_rescale_q(n, frame_time, gif_time) - av_rescale_q(n - 1, frame_time, gif_time));
    muxer_.Finish();
  }

 private:
  static void CheckPass(int pass) {
    if (pass != 0 && pass != 1)
      throw EncodeError(fmt::format("GIF has passes 0 and 1, not {}", pass));
  }

  av::FramePtr BuildPalette() {
    Push(stats_.frames, nullptr);
    av::FramePtr palette(av_frame_alloc());
    if (!palette) throw EncodeError("out of memory allocating a frame");
    av::Check(Filters().buffersink_get_frame(stats_.sink, palette.get()),
              "building the GIF palette");
    stats_.graph.reset();
    return palette;
  }

  void StartMapping(av::FramePtr palette) {
    AVFilterGraph* graph = map_.graph.get();
    map_.frames = AddFilter(graph, "buffer", "frames",
                            SourceArgs(settings_.width, settings_.height, settings_.fps));
    map_.palette = AddFilter(graph, "buffer", "palette",
                             SourceArgs(palette->width, palette->height, settings_.fps));
    AVFilterContext* paletteuse = AddFilter(graph, "paletteuse", "paletteuse",
                                            fmt::format("dither={}:diff_mode=rectangle", dither_));
    map_.sink = AddFilter(graph, "buffersink", "sink", "");
    Link(map_.frames, paletteuse, 0);
    Link(map_.palette, paletteuse, 1);
    Link(paletteuse, map_.sink);
    Configure(map_);
    // One palette frame, then end of stream: paletteuse keeps the last palette for every frame.
    palette->pts = 0;
    Push(map_.palette, palette.get());
    Push(map_.palette, nullptr);
  }

  void Drain() {
    for (;;) {
      const int err = Filters().buffersink_get_frame(map_.sink, filtered_.get());
      if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
      av::Check(err, "mapping a GIF frame to the palette");
      muxer_.Send(filtered_.get());
      av_frame_unref(filtered_.get());
    }
  }

  EncodeSettings settings_;
  std::string dither_;
  StreamMuxer muxer_;
  Graph stats_, map_;
  av::FramePtr filtered_;
  std::int64_t frames_[2] = {0, 0};
};

}  // namespace

std::unique_ptr<VideoEncoder> OpenGifEncoder(const std::string& path,
                                             const EncodeSettings& settings) {
  if (settings.fps > kMaxGifFps)
    throw EncodeError(fmt::format(
        "GIF cannot play {} fps: its frame delays are in 1/100 s and players slow delays under "
        "2/100 s down to 1/10 s; use --fps 50 or less (10, 20, 25 and 50 are exact)",
        settings.fps));
  return std::make_unique<GifEncoder>(path, settings);
}

}  // namespace warpreel
