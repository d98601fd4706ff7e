// warpreel render: a scene to MP4, WebM, GIF, y4m, and per-frame PNG or SVG.
#include <charconv>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "anim/timeline.h"
#include "app/commands.h"
#include "app/options.h"
#include "app/output.h"
#include "app/pipeline.h"
#include "app/progress.h"
#include "math/error.h"

namespace warpreel {
namespace {

struct RenderOptions {
  SceneOptions scene;
  FrameOptions frame;
  std::string output;
  std::string frames;
  std::string svg_dir, png_dir;
  int crf = -1;
  std::string preset = "medium";
  std::string dither = "sierra2_4a";
  bool yuv444 = false;
  int lookahead = -1;
  int threads = 0;
  bool quiet = false;
};

// One core's speed, measured: about 5e7 pixels/s through the raster and the encoder (x264 at 4k
// 6e7, VP9 3e7) and 2.5e6 dots/s through compose and raster. Beyond kHugeSeconds of one core's
// work (100000 frames at 4k are 4.6 hours) a render is refused unless --allow-huge.
constexpr double kSecondsPerPixel = 2e-8, kSecondsPerDot = 4e-7;
constexpr double kHugeSeconds = 1e4;
// Frame numbers are ints: a scene this long is a mistake in any case.
constexpr double kMaxFrames = 1e8;

int TotalFrames(const Scene& scene, int fps) {
  double seconds = SceneDuration(scene);
  if (seconds * fps > kMaxFrames)
    throw UserError(fmt::format("the scene lasts {:.0f} s, {:.3g} frames at {} fps: more than any video should have",
                                seconds, seconds * fps, fps));
  return FrameCount(seconds, fps);
}

// An encoder's message names the temporary it writes, which the user never sees: "writing the
// header of TEMP: No space left on device" becomes "OUT: writing the header: No space left on device".
std::string EncodeMessage(const EncodeError& e, const std::string& temp, const std::string& output) {
  std::string m = e.message;
  if (!temp.empty())
    for (const char* lead : {" of ", " to ", " for ", " "})
      for (std::size_t at; (at = m.find(lead + temp)) != std::string::npos;) m.erase(at, std::strlen(lead) + temp.size());
  return fmt::format("{}: {}", output, m);
}

// Frames A:B, either end optional, into first and last; an empty string, or what is wrong.
std::string ParseFrames(const std::string& text, int& first, int& last) {
  auto colon = text.find(':');
  if (colon == std::string::npos) return fmt::format("{}: expected A:B, e.g. --frames 0:120", text);
  auto number = [&](std::size_t from, std::size_t to, int& n) {
    if (from == to) return true;
    auto [end, error] = std::from_chars(text.data() + from, text.data() + to, n);
    return error == std::errc() && end == text.data() + to && n >= 0;
  };
  if (!number(0, colon, first) || !number(colon + 1, text.size(), last))
    return fmt::format("{}: A and B must be frame numbers, counted from 0", text);
  if (colon > 0 && colon + 1 < text.size() && first >= last)
    return fmt::format("{}: A:B renders frames A to B-1, so A must be less than B", text);
  return {};
}

void PrepareFolder(const std::string& dir, const char* flag) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw UserError(fmt::format("{} {}: cannot create the folder: {}", flag, dir, ec.message()));
  // A frame's temporary, made and removed now: an unwritable or full folder is found before the
  // render, not at its first frame
  TempOutput probe((std::filesystem::path(dir) / "frame_00000").string());
}

int Run(const RenderOptions& o) {
  const bool frames_only = o.output.empty() && (!o.svg_dir.empty() || !o.png_dir.empty());
  unsigned hw = std::thread::hardware_concurrency();
  int threads = o.threads > 0 ? o.threads : static_cast<int>(hw ? std::min(hw, 8u) : 2u);
  // The workers' threads and the encoder's opening one, made before the module starts loading
  // (see ThreadReserve)
  ThreadReserve reserve(frames_only ? 0 : threads + 1);
  if (!frames_only) PreloadEncodeModule();
  Scene scene = LoadSceneFromOptions(o.scene);
  FrameSize size = ResolveFrameSize(o.frame);
  // Once per scene, before any output exists: frames only place what is laid out here
  std::shared_ptr<const LabelBook> labels = TypesetSceneLabels(scene, o.scene);
  int total = TotalFrames(scene, size.fps);

  std::string output = o.output.empty() ? scene.name + ".mp4" : o.output;
  std::optional<VideoFormat> format;
  if (!frames_only) {
    format = VideoFormatFromPath(output);
    if (!format)
      throw UserError(fmt::format("-o {}: unknown video format; use .mp4, .webm, .gif or .y4m (or - for y4m on stdout)", output));
    // GIF delays are in 1/100 s and browsers slow anything faster than 50 fps down: a preset's
    // 60 fps becomes 50 unless --fps asks otherwise
    if (*format == VideoFormat::Gif && o.frame.fps == 0 && size.fps > 50) {
      size.fps = 50;
      total = TotalFrames(scene, size.fps);
    }
    if (*format != VideoFormat::Gif && (size.width % 2 || size.height % 2))
      throw UserError(fmt::format("--size {}x{}: {} needs an even width and height (yuv420p)", size.width, size.height,
                                  VideoFormatName(*format)));
  }
  if (o.lookahead >= 0 && format != VideoFormat::Mp4)
    throw UserError(fmt::format("--lookahead: x264's, for .mp4 only; {} has none", output));
  if (o.yuv444 && format != VideoFormat::Webm)
    throw UserError(fmt::format("--yuv444: for .webm only; {} is stored as 4:2:0 or RGB", output));
  int first = 0, last = total;
  if (!o.frames.empty()) {
    if (std::string problem = ParseFrames(o.frames, first, last); !problem.empty())
      throw UserError(fmt::format("--frames {}", problem));
    if (first < 0 || last > total || first >= last)
      throw UserError(fmt::format("--frames {}: the scene has frames 0:{} at {} fps", o.frames, total, size.fps));
  }

  double work = (last - first) * (kSecondsPerPixel * size.width * size.height + kSecondsPerDot * scene.count);
  if (work > kHugeSeconds && !o.scene.allow_huge)
    throw UserError(fmt::format(
        "{} frames of {}x{} with {} points are about {:.0f} hours of one core's work; pass "
        "--allow-huge to insist",
        last - first, size.width, size.height, scene.count, work / 3600));
  CheckMemory(scene, size, threads, format.has_value(), o.scene.allow_huge);
  if (!o.svg_dir.empty()) PrepareFolder(o.svg_dir, "--svg-frames");
  if (!o.png_dir.empty()) PrepareFolder(o.png_dir, "--png-frames");

  InstallInterruptHandlers();
  bool to_stdout = output == "-";
  std::unique_ptr<TempOutput> temp;
  if (format && !to_stdout) {
    RemoveStaleTemporaries(output);
    temp = std::make_unique<TempOutput>(output);
  }

  RenderJob job;
  job.scene = &scene;
  job.labels = labels;
  job.width = size.width, job.height = size.height, job.fps = size.fps;
  job.first = first, job.last = last;
  job.threads = threads;
  job.format = format;
  job.video_path = to_stdout ? "-" : temp ? temp->temp_path() : "";
  job.encode.crf = o.crf;
  job.encode.preset = o.preset;
  job.encode.yuv444 = o.yuv444;
  job.encode.lookahead = o.lookahead;
  job.encode.gif_dither = o.dither;
  job.png_dir = o.png_dir, job.svg_dir = o.svg_dir;
  job.progress = ProgressWanted(o.quiet);
  job.reserve = &reserve;
  RenderStats stats;
  try {
    stats = RunRender(job);
  } catch (const EncodeError& e) {
    throw UserError(EncodeMessage(e, temp ? temp->temp_path() : std::string(), output));
  } catch (const std::bad_alloc&) {
    throw UserError(fmt::format("out of memory (the estimate was {:.1f} GB)", EstimateMemory(scene, size, threads, format.has_value()) / 1e9));
  }
  if (temp) temp->Commit();

  std::string what = frames_only ? (o.png_dir.empty() ? o.svg_dir : o.png_dir) + "/" : output;
  if (frames_only && !o.png_dir.empty() && !o.svg_dir.empty()) what = o.png_dir + "/ and " + o.svg_dir + "/";
  fmt::print(stderr, "wrote {}: {} frames, {}x{} at {} fps, {:.3g} s (rendered in {:.2f} s)\n", what, stats.frames,
             size.width, size.height, size.fps, static_cast<double>(stats.frames) / size.fps, stats.seconds);
  return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = root.add_subcommand("render", "render a scene to video (MP4, WebM, GIF, y4m) and per-frame PNG/SVG");
  AddSceneOptions(*cmd, o->scene, false);
  AddFrameOptions(*cmd, o->frame, "final");
  cmd->add_option("-o,--output", o->output, "output file: .mp4, .webm, .gif, .y4m, or - for y4m on stdout (default <scene>.mp4)");
  cmd->add_option("--frames", o->frames, "render frames A..B-1 only (split a long render across machines)")
      ->type_name("A:B")
      ->check(CLI::Validator(
          [](std::string& text) {
            int first = 0, last = 1;
            return ParseFrames(text, first, last);
          },
          "A:B"));
  cmd->add_option("--svg-frames", o->svg_dir, "also write every frame as SVG into DIR")->type_name("DIR");
  cmd->add_option("--png-frames", o->png_dir, "also write every frame as PNG into DIR")->type_name("DIR");
  cmd->add_option("--crf", o->crf, "quality: lower is better and larger (H.264 default 23, VP9 32)")->check(CLI::Range(0, 63));
  cmd->add_option("--preset", o->preset, "x264 preset, ultrafast..veryslow (VP9: mapped to cpu-used)")
      ->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"}))
      ->capture_default_str();
  cmd->add_option("--dither", o->dither, "GIF dithering: none, bayer, floyd_steinberg, sierra2, sierra2_4a")
      ->check(CLI::IsMember({"none", "bayer", "floyd_steinberg", "sierra2", "sierra2_4a"}))
      ->capture_default_str();
  cmd->add_flag("--yuv444", o->yuv444, "WebM only: keep full-resolution chroma");
  cmd->add_option("--lookahead", o->lookahead,
                  "MP4 only: frames x264 looks ahead (default: the preset's, 40 at medium); each costs ~7 MB at "
                  "1080p, 0 turns the macroblock tree off")
      ->check(CLI::Range(0, 250));
  cmd->add_option("--threads", o->threads, "render threads (default: the number of cores); output is identical for any value")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--quiet", o->quiet, "no progress bar (the one-line summary is still printed)");
  cmd->callback([o, &run] { run = [o] { return Run(*o); }; });
}

}  // namespace warpreel
