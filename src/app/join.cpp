// warpreel join: segments rendered with --frames A:B, concatenated without re-encoding.
#include <filesystem>
#include <memory>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/output.h"
#include "encode/encoder.h"
#include "encode/join.h"
#include "encode/probe.h"
#include "math/error.h"

namespace warpreel {
namespace {

struct JoinOptions {
  std::string output;
  std::vector<std::string> segments;
};

/// The container the segments' codec goes in: H.264 in MP4, VP9 in WebM.
std::string_view ContainerOf(const std::string& codec) {
  if (codec == "h264") return "mp4";
  if (codec == "vp9") return "webm";
  return "";
}

int Run(const JoinOptions& o) {
  const std::optional<VideoFormat> format = VideoFormatFromPath(o.output);
  if (!format || (*format != VideoFormat::Mp4 && *format != VideoFormat::Webm))
    throw UserError(fmt::format("{}: only .mp4 and .webm join without re-encoding", o.output));
  for (const std::string& segment : o.segments) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(segment, ec))
      throw UserError(fmt::format("{}: no such segment file", segment));
    if (std::filesystem::equivalent(segment, o.output, ec))
      throw UserError(fmt::format("{} is both the output and a segment", segment));
  }
  // The temporary name has no video extension, so the container is checked here, by name.
  const VideoInfo first = ProbeVideo(o.segments[0]);
  if (ContainerOf(first.codec) != VideoFormatName(*format))
    throw UserError(fmt::format("{} holds {} video, which does not go into {} without re-encoding",
                                o.segments[0], first.codec, o.output));

  InstallInterruptHandlers();
  TempOutput temp(o.output);
  JoinVideos(o.segments, temp.temp_path());
  ThrowIfInterrupted();
  const VideoInfo joined = ProbeVideo(temp.temp_path());
  temp.Commit();
  fmt::print(stderr, "wrote {}: {} frames, {}x{} at {:.4g} fps, {:.3g} s, from {} segments\n",
             o.output, joined.frames, joined.width, joined.height, joined.fps, joined.duration_s,
             o.segments.size());
  return 0;
}

}  // namespace

void AddJoinCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<JoinOptions>();
  CLI::App* cmd = root.add_subcommand(
      "join",
      "concatenate segments rendered with --frames A:B into one video, without re-encoding");
  cmd->add_option("OUT", o->output, "the joined video (.mp4 or .webm, as the segments)")
      ->required();
  cmd->add_option("SEGMENT", o->segments,
                  "segments in playing order, rendered with the same settings")
      ->required()
      ->expected(1, -1);
  cmd->callback([o, &run] { run = [o] { return Run(*o); }; });
}

}  // namespace warpreel
