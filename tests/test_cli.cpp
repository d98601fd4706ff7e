// End to end: the commands of the README, run as a user would, and their outputs reopened.
#include <catch2/catch.hpp>

#include <cairo.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli.h"
#include "encode/probe.h"
#include "math/vecmath.h"

using namespace warpreel;
using namespace warpreel::test;

TEST_CASE("render writes a draft MP4 whose frames and duration are the timeline's", "[cli]") {
  TempDir dir("render");
  CommandResult r = RunWarpreel(
      "render cosine_hemisphere --quality draft --size 320x240 --quiet -o teaser.mp4", dir.path);
  INFO(r.output);
  REQUIRE(r.status == 0);
  // 1 s hold, then 2 + 1.5 and 2 + 2 s: 8.5 s at 15 fps
  CHECK_THAT(r.output,
             Catch::StartsWith("wrote teaser.mp4: 128 frames, 320x240 at 15 fps, 8.53 s"));
  VideoInfo info = ProbeVideo((dir.path / "teaser.mp4").string());
  CHECK(info.codec == "h264");
  CHECK(info.pix_fmt == "yuv420p");
  CHECK(info.width == 320);
  CHECK(info.height == 240);
  CHECK(info.frames == 128);
  CHECK(info.duration_s == Approx(128.0 / 15).epsilon(1e-3));
  CHECK(std::filesystem::directory_iterator(dir.path) != std::filesystem::directory_iterator());
  int files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary left behind
}

TEST_CASE("two renders, with different thread counts, are byte-identical", "[cli]") {
  TempDir dir("determinism");
  auto a = RunWarpreel(
      "render --quality draft --size 256x144 --fps 10 --quiet --threads 1 -o a.mp4", dir.path);
  auto b = RunWarpreel(
      "render --quality draft --size 256x144 --fps 10 --quiet --threads 2 -o b.mp4", dir.path);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  std::string x = ReadFile(dir.path / "a.mp4"), y = ReadFile(dir.path / "b.mp4");
  CHECK(x.size() > 1000);
  CHECK(x == y);
}

TEST_CASE("a held picture written again is the frame drawn anew", "[cli]") {
  // The triangle scene is planar and holds each of its stages: without per-frame files its held
  // frames are drawn once and fed again; with --png-frames every frame is drawn. Same bytes, in
  // every format
  TempDir dir("repeats");
  for (const char* ext : {"y4m", "mp4", "gif"}) {
    INFO(ext);
    const std::string common = "render triangle --size 256x144 --fps 10 --quiet ";
    auto a = RunWarpreel(common + "-o a." + ext, dir.path);
    auto b = RunWarpreel(common + "--png-frames png_" + ext + " -o b." + ext, dir.path);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    const std::string x = ReadFile(dir.path / ("a." + std::string(ext)));
    CHECK(x.size() > 1000);
    CHECK(x == ReadFile(dir.path / ("b." + std::string(ext))));
  }
}

namespace {

/// The nice values of a running process's threads, from /proc (empty once it has exited).
std::vector<int> ThreadNiceValues(pid_t pid) {
  std::vector<int> nice;
  std::error_code error;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    const std::string stat = ReadFile(task.path() / "stat");
    const auto end_of_name = stat.rfind(')');  // the name may hold spaces and parentheses
    if (end_of_name == std::string::npos) continue;
    std::istringstream fields(stat.substr(end_of_name + 2));
    std::string field;
    // After the name: state is field 3 of stat(5), nice field 19
    for (int i = 3; i < 19 && fields >> field; ++i) {
    }
    int value;
    if (fields >> value) nice.push_back(value);
  }
  return nice;
}

}  // namespace

TEST_CASE("render draws on threads of the lowest priority beside threads that are not", "[cli]") {
  // The workers yield to the encoder (nice 19), which keeps the process's own priority: seen in
  // /proc while a render runs
  TempDir dir("nice");
  const int base = getpriority(PRIO_PROCESS, 0);
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (chdir(dir.path.c_str()) == 0)
      execl(WARPREEL_BINARY, "warpreel", "render", "--quality", "draft", "--fps", "30", "--quiet",
            "-o", "t.mp4", static_cast<char*>(nullptr));
    _exit(127);
  }
  bool lowest = false, own = false;
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    for (int nice : ThreadNiceValues(pid)) {
      lowest = lowest || nice == 19;
      own = own || nice == base;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(lowest);
  if (base < 19) CHECK(own);
}

TEST_CASE("a misspelled warp is an error with its line, exit 1 and no output", "[cli]") {
  TempDir dir("badwarp");
  WriteFile(dir.path / "scene.toml",
            "[points]\ncount = 16\n\n[[stage]]\nwarp = \"square\"\n\n[[stage]]\nwarp = "
            "\"cosine_hemisphre\"\n");
  CommandResult r = RunWarpreel("render scene.toml --quality draft -o out.mp4", dir.path);
  CHECK(r.status == 1);
  CHECK(r.output ==
        "error: scene.toml:8:8: unknown warp \"cosine_hemisphre\"; did you mean "
        "\"cosine_hemisphere\"?\n");
  CHECK_FALSE(std::filesystem::exists(dir.path / "out.mp4"));
}

TEST_CASE("bad usage exits 2, --help exits 0 on every subcommand", "[cli]") {
  CHECK(RunWarpreel("render --quality superb").status == 2);
  CHECK(RunWarpreel("frobnicate").status == 2);
  for (const char* sub : {"render", "stage", "check", "list"}) {
    INFO(sub);
    CommandResult r = RunWarpreel(std::string(sub) + " --help");
    CHECK(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("Usage"));
  }
}

TEST_CASE("stage writes a still and the points of the cosine stage", "[cli]") {
  TempDir dir("stage");
  CommandResult r = RunWarpreel(
      "stage cosine_hemisphere --stage 3 --size 320x240 -o cosine.png --points cosine.csv --count "
      "256",
      dir.path);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(std::filesystem::file_size(dir.path / "cosine.png") > 1000);
  std::string csv = ReadFile(dir.path / "cosine.csv");
  CHECK_THAT(csv, Catch::StartsWith("id,u1,u2,x,y,z,pdf,pdf_jacobian\n0,"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 257);
  // The claimed pdf, cos(theta)/pi, and the density derived from the map agree at every point
  std::istringstream rows(csv);
  std::string row;
  std::getline(rows, row);
  int compared = 0;
  while (std::getline(rows, row)) {
    std::vector<double> v;
    std::istringstream cells(row);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 8);
    CHECK(v[6] == Approx(v[5] / Pi<double>).epsilon(1e-12));
    CHECK(v[7] == Approx(v[6]).epsilon(1e-6));
    ++compared;
  }
  CHECK(compared == 256);
  CommandResult by_name =
      RunWarpreel("stage cosine_hemisphere --stage cosine_hemisphre -o x.png", dir.path);
  CHECK(by_name.status == 1);
  CHECK_THAT(by_name.output, Catch::Contains("did you mean \"cosine_hemisphere\""));
}

TEST_CASE("stage --histogram draws the chi-square histogram and the pdf beside the still",
          "[cli]") {
  TempDir dir("stage-histogram");
  CommandResult r = RunWarpreel(
      "stage cosine_hemisphere --stage 3 --size 320x240 --histogram -o h.png", dir.path);
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.output, Catch::Contains("800x240") && Catch::Contains("chi-square") &&
                           Catch::Contains(": pass"));
  std::string path = (dir.path / "h.png").string();
  cairo_surface_t* png = cairo_image_surface_create_from_png(path.c_str());
  REQUIRE(cairo_surface_status(png) == CAIRO_STATUS_SUCCESS);
  // The still keeps its size; the two maps take two heights to its right
  CHECK(cairo_image_surface_get_width(png) == 800);
  CHECK(cairo_image_surface_get_height(png) == 240);
  const unsigned char* data = cairo_image_surface_get_data(png);
  int stride = cairo_image_surface_get_stride(png);
  std::uint32_t background;
  std::memcpy(&background, data + 2 * stride + 4 * 2, 4);
  int drawn = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 330; x < 800; ++x) {
      std::uint32_t pixel;
      std::memcpy(&pixel, data + y * stride + 4 * x, 4);
      drawn += pixel != background;
    }
  cairo_surface_destroy(png);
  CHECK(drawn > 470 * 240 / 4);

  // The naive barycentric map is drawn with its verdict: it fails, as it should
  CommandResult naive = RunWarpreel(
      "stage triangle --panel 2 --stage 2 --size 320x240 --histogram -o n.svg", dir.path);
  INFO(naive.output);
  REQUIRE(naive.status == 0);
  CHECK_THAT(naive.output,
             Catch::Contains("triangle_barycentric_naive") && Catch::Contains(": FAIL"));
  CHECK_THAT(ReadFile(dir.path / "n.svg"), Catch::Contains("width=\"800\""));
}

TEST_CASE("stills need no video module, and a render without it says what is missing", "[cli]") {
  TempDir dir("no-module");
  std::filesystem::copy_file(WARPREEL_BINARY, dir.path / "warpreel");
  auto run = [&](const std::string& args) {
    std::string command = "cd '";
    command += dir.path.string();
    command += "' && ./warpreel ";
    command += args;
    return RunShell(command + " 2>&1");
  };
  CommandResult still = run("stage cosine_hemisphere --stage 2 --size 160x90 -o s.png");
  INFO(still.output);
  CHECK(still.status == 0);
  CHECK(std::filesystem::exists(dir.path / "s.png"));
  CommandResult video = run("render cosine_hemisphere --size 160x90 --fps 5 -o v.mp4");
  INFO(video.output);
  CHECK(video.status == 1);
  CHECK_THAT(video.output, Catch::Contains("the video module libwarpreel_encode.so is missing"));
  CHECK_FALSE(std::filesystem::exists(dir.path / "v.mp4"));
}

TEST_CASE("an existing file survives a failed render", "[cli]") {
  TempDir dir("atomic");
  WriteFile(dir.path / "out.mp4", "precious");
  WriteFile(dir.path / "scene.toml", "[[stage]]\nwarp = \"square\"\nhold = -1\n");
  CommandResult r = RunWarpreel("render scene.toml -o out.mp4", dir.path);
  CHECK(r.status == 1);
  CHECK(ReadFile(dir.path / "out.mp4") == "precious");
  CommandResult odd = RunWarpreel("render --size 321x240 -o odd.mp4", dir.path);
  CHECK(odd.status == 1);
  CHECK_THAT(odd.output, Catch::Contains("even width and height"));
}
