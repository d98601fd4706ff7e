// Bench section 6: the reference scene of the issue (tests/bench/reference.toml) as whole
// processes: warpreel, ffmpeg encoding our y4m (the floor), and matplotlib, when installed.
// tests/bench/compare.sh runs the same with hyperfine; this is the in-run summary.
#include <fmt/format.h>

#include "bench/bench.h"

namespace warpreel::bench {

std::optional<Table> ReferenceTable(const Context& context) {
  const std::string scene = FindBenchFile("reference.toml");
  if (scene.empty()) {
    fmt::print(
        stderr,
        "bench: reference comparison skipped: tests/bench/reference.toml not found (run from the "
        "source folder)\n");
    return std::nullopt;
  }
  const bool ffmpeg = Succeeds({"ffmpeg", "-hide_banner", "-version"});
  const std::string script = FindBenchFile("matplotlib_reference.py");
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"})
    if (!script.empty() && Succeeds({candidate, "-c", "import matplotlib, numpy"})) {
      python = candidate;
      break;
    }

  Table table;
  table.id = "reference";
  table.title =
      "6. The reference scene (2000 dots, square → disk → disk, 4 s, libx264 crf 23 medium "
      "yuv420p), "
      "whole processes";
  table.columns = {"tool", "size", "frames", "wall s", "peak MB", "× warpreel"};
  ScratchDir scratch;
  const int runs = context.quick ? 1 : 3;
  struct Size {
    const char* quality;
    const char* size;
    int fps, frames;
  };
  std::vector<Size> sizes = {{"draft", "854x480", 15, 60}};
  if (!context.quick) sizes.push_back({"final", "1920x1080", 60, 240});
  const std::string self = SelfPath();
  for (const Size& s : sizes) {
    const std::string out = scratch.file("out.mp4"), y4m = scratch.file("ref.y4m");
    std::vector<std::string> tools = {"warpreel render"};
    std::vector<std::vector<std::string>> commands = {
        {self, "render", scene, "--quality", s.quality, "-o", out, "--quiet"}};
    if (ffmpeg &&
        RunTimed({self, "render", scene, "--quality", s.quality, "-o", y4m, "--quiet"}).ok) {
      tools.push_back("ffmpeg from our y4m (floor)");
      commands.push_back({"ffmpeg", "-y", "-loglevel", "error", "-i", y4m, "-c:v", "libx264",
                          "-crf", "23", "-preset", "medium", "-pix_fmt", "yuv420p", out});
    }
    if (!python.empty()) {
      tools.push_back("matplotlib FuncAnimation");
      commands.push_back(
          {python, script, "--size", s.size, "--fps", std::to_string(s.fps), "-o", out});
    }
    const std::vector<Timed> timed = InterleavedMedians(runs, commands);
    const Timed& ours = timed.front();
    for (std::size_t k = 0; k < tools.size(); ++k) {
      const Timed& t = timed[k];
      table.rows.push_back({Label(tools[k]), Label(s.size), Number(s.frames, "{:.0f}"),
                            t.ok ? Number(t.seconds, "{:.2f}") : Label("failed"),
                            Number(t.peak_mb, "{:.0f}"),
                            t.ok && ours.ok ? Number(t.seconds / ours.seconds, "{:.2f}") : None()});
    }
  }
  table.rows.push_back({Label("Manim CE (reported)"), Label("854x480"), Number(60, "{:.0f}"),
                        Label("17.3"), None(), None()});
  table.rows.push_back({Label("Manim CE (reported)"), Label("1920x1080"), Number(240, "{:.0f}"),
                        Label("64.6"), Label("664"), None()});
  table.notes = {
      fmt::format("{}; × warpreel = that tool's time over warpreel's. {}",
                  runs > 1
                      ? fmt::format("median of {} rounds, each running every tool in turn", runs)
                      : std::string("one run each"),
                  context.quick ? "--quick measures 480p15 only." : ""),
      "Manim CE is not installable here (not in Debian, no PyPI access): its rows are the issue's "
      "numbers, reported, "
      "not measured here.",
      "Every process here runs with transparent huge pages off, as warpreel does (it turns them "
      "off "
      "for itself and the processes it starts): where a VM's host takes free memory back, a huge "
      "page's first touch costs up to 20 times a small page's, and ffmpeg as installed (x264 asks "
      "for huge pages) is slower for it than x264's own work; tests/bench/compare.sh measures "
      "both."};
  if (!ffmpeg) table.notes.push_back("ffmpeg not found: no floor row.");
  if (python.empty())
    table.notes.push_back("python3 with matplotlib and numpy not found: no matplotlib row.");
  return table;
}

}  // namespace warpreel::bench
