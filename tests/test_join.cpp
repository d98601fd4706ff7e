// Splitting a render across machines: segments rendered with --frames A:B and joined by
// `warpreel join` play exactly as the render made in one go.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include "cli.h"
#include "encode/compare.h"
#include "encode/probe.h"

using namespace warpreel;
using namespace warpreel::test;

namespace {

// Two stages, so every frame of the move differs from the last: 1 s at 15 fps is 15 frames.
constexpr const char* kScene = R"(
[points]
pattern = "jittered"
count = 200

[[stage]]
warp = "square"
hold = 0.2

[[stage]]
warp = "uniform_disk_concentric"
transition = 0.6
hold = 0.2
)";

constexpr const char* kFlags = "--size 160x96 --fps 15 --quiet";

}  // namespace

TEST_CASE("segments joined by warpreel join are frame-for-frame the single render", "[join]") {
  TempDir dir("join-cli");
  WriteFile(dir.path / "scene.toml", kScene);
  // crf 0 is x264's lossless mode: decoded frames are the exact frames, whichever encode made them
  const std::string lossless = std::string(kFlags) + " --crf 0";
  REQUIRE(
      RunWarpreel(fmt::format("render scene.toml -o whole.mp4 {}", lossless), dir.path).status ==
      0);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o a.mp4 --frames 0:6 {}", lossless), dir.path)
              .status == 0);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o b.mp4 --frames 6: {}", lossless), dir.path)
              .status == 0);
  CommandResult join = RunWarpreel("join joined.mp4 a.mp4 b.mp4", dir.path);
  INFO(join.output);
  REQUIRE(join.status == 0);
  CHECK_THAT(join.output, Catch::Contains("wrote joined.mp4: 15 frames"));

  const std::string whole = (dir.path / "whole.mp4").string(),
                    joined = (dir.path / "joined.mp4").string();
  VideoComparison c = CompareVideos(whole, joined);
  CHECK(c.frames_a == 15);
  CHECK(c.frames_b == 15);
  CHECK(c.same_layout);
  CHECK(c.same_timestamps);
  CHECK(c.differing_frames == 0);
  CHECK(c.max_difference == 0);

  const VideoInfo a = ProbeVideo(whole, true), b = ProbeVideo(joined, true);
  CHECK(b.frames == a.frames);
  CHECK(b.duration_s == Approx(a.duration_s).margin(1e-6));
  CHECK(b.duration_s == Approx(1.0).margin(1e-6));
  CHECK(b.fps == Approx(a.fps));

  // Lossless means lossless: the joined frames are also the y4m frames of the same render
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o whole.y4m {}", kFlags), dir.path).status ==
          0);
  VideoComparison raw = CompareVideos((dir.path / "whole.y4m").string(), joined);
  CHECK(raw.frames_a == 15);
  CHECK(raw.differing_frames == 0);
}

TEST_CASE("WebM segments join with the single render's frame count, times and duration", "[join]") {
  TempDir dir("join-webm");
  WriteFile(dir.path / "scene.toml", kScene);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o whole.webm {}", kFlags), dir.path).status ==
          0);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o a.webm --frames :9 {}", kFlags), dir.path)
              .status == 0);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o b.webm --frames 9:15 {}", kFlags), dir.path)
              .status == 0);
  REQUIRE(RunWarpreel("join joined.webm a.webm b.webm", dir.path).status == 0);
  // VP9 is lossy here: each segment is its own encode, so only the timing must be the same
  VideoComparison c =
      CompareVideos((dir.path / "whole.webm").string(), (dir.path / "joined.webm").string());
  CHECK(c.frames_a == 15);
  CHECK(c.frames_b == 15);
  CHECK(c.same_timestamps);
  CHECK(ProbeVideo((dir.path / "joined.webm").string()).duration_s == Approx(1.0).margin(1e-3));
}

TEST_CASE("join refuses what it cannot join without re-encoding, and keeps no partial file",
          "[join]") {
  TempDir dir("join-refuse");
  WriteFile(dir.path / "scene.toml", kScene);
  REQUIRE(RunWarpreel(fmt::format("render scene.toml -o a.mp4 --frames 0:6 {}", kFlags), dir.path)
              .status == 0);
  // A segment rendered at another size, as a job with a forgotten flag would
  REQUIRE(
      RunWarpreel("render scene.toml -o b.mp4 --frames 6: --size 128x96 --fps 15 --quiet", dir.path)
          .status == 0);

  CommandResult settings = RunWarpreel("join out.mp4 a.mp4 b.mp4", dir.path);
  CHECK(settings.status == 1);
  CHECK_THAT(settings.output,
             Catch::Contains("b.mp4") && Catch::Contains("size") && Catch::Contains("differ"));
  CHECK_FALSE(std::filesystem::exists(dir.path / "out.mp4"));

  CommandResult gif = RunWarpreel("join out.gif a.mp4", dir.path);
  CHECK(gif.status == 1);
  CHECK_THAT(gif.output, Catch::Contains("only .mp4 and .webm"));

  CommandResult container = RunWarpreel("join out.webm a.mp4", dir.path);
  CHECK(container.status == 1);
  CHECK_THAT(container.output, Catch::Contains("h264"));

  CommandResult missing = RunWarpreel("join out.mp4 a.mp4 nothing.mp4", dir.path);
  CHECK(missing.status == 1);
  CHECK_THAT(missing.output, Catch::Contains("nothing.mp4"));

  CHECK(RunWarpreel("join out.mp4", dir.path).status == 2);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path))
    files += entry.is_regular_file();
  CHECK(files == 3);  // scene.toml, a.mp4, b.mp4: nothing left behind
}
