// warpreel bench: the speed-versus-accuracy tables, measured in this run on this machine.
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include "app/bench.h"
#include "app/commands.h"
#include "app/output.h"
#include "math/error.h"

namespace warpreel {
namespace bench {

Cell Label(std::string text) {
  return {std::move(text), std::nullopt};
}

Cell Number(double value, const char* format) {
  return {fmt::format(fmt::runtime(format), value), value};
}

Cell None() {
  return {"—", std::nullopt};
}

namespace {

/// Columns a UTF-8 string takes in a terminal (every code point one column: no wide glyphs here).
std::size_t DisplayWidth(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

std::string Pad(const std::string& s, std::size_t width, bool right) {
  std::string fill(width - std::min(width, DisplayWidth(s)), ' ');
  return right ? fill + s : s + fill;
}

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

/// CSV in long form (table, row, column, value), one line per cell: one file holds tables of
/// different shapes. Numbers are written in full, labels as their text.
std::string Csv(const std::vector<Table>& tables) {
  auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string csv = "table,row,column,value\n";
  for (const Table& t : tables)
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t i = 0; i < t.rows[r].size() && i < t.columns.size(); ++i) {
        const Cell& cell = t.rows[r][i];
        if (!cell.value && cell.text == "—") continue;
        csv += fmt::format("{},{},{},{}\n", t.id, r + 1, quote(t.columns[i]),
                           cell.value ? fmt::format("{:.9g}", *cell.value) : quote(cell.text));
      }
  return csv;
}

struct BenchOptions {
  bool quick = false;
  std::string csv;
};

int Run(const BenchOptions& o) {
  auto start = std::chrono::steady_clock::now();
  Context context{o.quick};
  fmt::print("warpreel bench{}  {}\n", o.quick ? " --quick" : "", Now());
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
  auto section = [&](const char* what, auto make) {
    fmt::print(stderr, "bench: {}...\n", what);
    auto t0 = std::chrono::steady_clock::now();
    Table table = make(context);
    table.notes.push_back(fmt::format("(section measured in {:.1f} s)", SecondsSince(t0)));
    PrintTable(table);
    tables.push_back(std::move(table));
  };
  section("warps", WarpTable);
  section("points versus picture accuracy", AccuracyTable);
  section("quality presets", QualityTable);
  section("encoder settings", EncoderTable);
  section("drawing targets", TargetTable);
  fmt::print(stderr, "bench: reference scene...\n");
  if (std::optional<Table> reference = ReferenceTable(context)) {
    PrintTable(*reference);
    tables.push_back(std::move(*reference));
  }
  fmt::print("load average after the run: {}; total {:.1f} s\n", LoadAverage(),
             SecondsSince(start));
  if (!o.csv.empty()) {
    WriteFileAtomically(o.csv, Csv(tables));
    fmt::print(stderr, "wrote {}\n", o.csv);
  }
  return 0;
}

}  // namespace

void PrintTable(const Table& table) {
  std::vector<std::size_t> width(table.columns.size(), 0);
  for (std::size_t i = 0; i < table.columns.size(); ++i) width[i] = DisplayWidth(table.columns[i]);
  for (const auto& row : table.rows)
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], DisplayWidth(row[i].text));
  // A column is right-aligned when it holds numbers
  std::vector<bool> numeric(width.size(), false);
  for (const auto& row : table.rows)
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      if (row[i].value) numeric[i] = true;
  std::string out = fmt::format("{}\n", table.title);
  auto line = [&](auto cell_text) {
    std::string s;
    for (std::size_t i = 0; i < width.size(); ++i)
      s += (i ? "  " : "") + Pad(cell_text(i), width[i], numeric[i]);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out += s + "\n";
  };
  line([&](std::size_t i) { return table.columns[i]; });
  std::size_t total = 0;
  for (std::size_t w : width) total += w;
  out += std::string(total + 2 * (width.size() - 1), '-') + "\n";
  for (const auto& row : table.rows)
    line([&](std::size_t i) { return i < row.size() ? row[i].text : std::string(); });
  for (const std::string& note : table.notes) out += note + "\n";
  fmt::print("{}\n", out);
  std::fflush(stdout);
}

ScratchDir::ScratchDir() {
  static int counter = 0;
  path = (std::filesystem::temp_directory_path() /
          fmt::format("warpreel-bench-{}-{}", ::getpid(), counter++))
             .string();
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

std::string ScratchDir::file(const std::string& name) const {
  return (std::filesystem::path(path) / name).string();
}

double FileBytes(const std::string& path) {
  std::error_code ec;
  auto n = std::filesystem::file_size(path, ec);
  return ec ? 0.0 : static_cast<double>(n);
}

}  // namespace bench

void AddBenchCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<bench::BenchOptions>();
  CLI::App* cmd = root.add_subcommand(
      "bench", "measure speed against accuracy: warps, point counts, presets, encoders");
  cmd->add_flag("--quick", o->quick, "fewer samples, frames and settings: under a minute");
  cmd->add_option("--csv", o->csv, "also write every cell as CSV: table,row,column,value")
      ->type_name("FILE");
  cmd->callback([o, &run] { run = [o] { return bench::Run(*o); }; });
}

}  // namespace warpreel
