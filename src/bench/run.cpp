// `warpreel bench`'s sections in order, under a header naming the machine, its load and the build:
// the numbers of a busy machine are not those of an idle one.
#include <cstdio>
#include <ctime>
#include <fstream>
#include <thread>

#include <fmt/format.h>

#include "bench/bench.h"

namespace warpreel::bench {
namespace {

/// The "model name" line of /proc/cpuinfo.
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown CPU";
}

/// The 1-minute load average: the numbers of a busy machine are not those of an idle one.
std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one.empty() ? "unknown" : fmt::format("{} {} {}", one, five, fifteen);
}

std::string Now() {
  std::time_t t = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&t));
  return text;
}

}  // namespace

std::vector<Table> RunAll(const Context& context) {
  auto start = std::chrono::steady_clock::now();
  fmt::print("warpreel bench{}  {}\n", context.quick ? " --quick" : "", Now());
  fmt::print("machine: {}, {} cores, load average {} (before the run)\n", CpuModel(),
             std::thread::hardware_concurrency(), LoadAverage());
  fmt::print("build: {} {}\n\n", __VERSION__,
#ifdef NDEBUG
             "release"
#else
             "debug (assertions on: slower than a release build)"
#endif
  );
  std::fflush(stdout);

  std::vector<Table> tables;
  const auto wanted = [&](const char* id) { return context.only.empty() || context.only == id; };
  // A section whose make returns nullopt (a file or a tool it needs is missing) prints nothing
  auto section = [&](const char* id, const char* what, auto make) {
    if (!wanted(id)) return;
    fmt::print(stderr, "bench: {}...\n", what);
    auto t0 = std::chrono::steady_clock::now();
    std::optional<Table> table = make(context);
    if (!table) return;
    table->notes.push_back(fmt::format("(section measured in {:.1f} s)", SecondsSince(t0)));
    PrintTable(*table);
    tables.push_back(std::move(*table));
  };
  section("warps", "warps", WarpTable);
  section("accuracy", "points versus picture accuracy", AccuracyTable);
  section("quality", "quality presets", QualityTable);
  section("encoder", "encoder settings", EncoderTable);
  section("targets", "drawing targets", TargetTable);
  section("reference", "reference scene", ReferenceTable);
  section("math", "typeset labels", MathTable);
  section("formulas", "a scene's own warps", FormulaTable);
  section("frames", "a frame's cost per scene", FrameTable);
  fmt::print("load average after the run: {}; total {:.1f} s\n", LoadAverage(),
             SecondsSince(start));
  return tables;
}

}  // namespace warpreel::bench
