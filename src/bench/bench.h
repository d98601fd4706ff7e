#pragma once
// `warpreel bench`: the tables its sections fill, and the timing they share. Every
// number in a table is measured in the run that prints it.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace warpreel::bench {

/// One table cell: the text shown, and the number behind it for --csv (none for labels).
struct Cell {
  std::string text;
  std::optional<double> value;
};

/// A labelled cell.
Cell Label(std::string text);
/// A number shown with fmt's format spec (e.g. "{:.2f}"), stored exactly for --csv.
Cell Number(double value, const char* format = "{:.3g}");
/// "—", for a measurement that does not apply to the row.
Cell None();

struct Table {
  std::string id;     ///< short name for the CSV ("warps", "accuracy", ...)
  std::string title;  ///< heading printed above it
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
  std::vector<std::string> notes;  ///< printed under the table
};

/// What every section is given.
struct Context {
  bool quick = false;
  std::string only;  ///< the one section to run (its name for --only), or "" for all
};

/// Seconds on the steady clock since start.
inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// The least of `repeats` timings of f, in seconds: the run least disturbed by other processes.
template <typename F>
double BestOf(int repeats, F&& f) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, SecondsSince(start));
  }
  return best;
}

/// Prints the table with aligned columns (labels left, numbers right) to stdout.
void PrintTable(const Table& table);
/// The tables in long form (table, row, column, value), one line per cell: one file holds
/// tables of different shapes. Numbers are written in full, labels as their text.
std::string Csv(const std::vector<Table>& tables);

/// A fresh folder for a section's scratch files, removed with the object.
struct ScratchDir {
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string file(const std::string& name) const;
  std::string path;
};

/// File size in bytes, 0 when it does not exist.
double FileBytes(const std::string& path);

/// A child process's wall time and peak resident memory.
struct Timed {
  double seconds = 0;
  double peak_mb = 0;
  bool ok = false;  ///< it ran and exited with status 0
};

/// Runs argv (searched in PATH) with stdout and stderr discarded; peak memory is the largest
/// VmHWM of the child and its descendants, sampled every 5 ms.
Timed RunTimed(const std::vector<std::string>& argv);
/// The median of `runs` runs by wall time; the first failed run if one fails.
Timed MedianRun(int runs, const std::vector<std::string>& argv);
/// The median of each command over `runs` rounds that run every command in turn, so that a
/// machine whose speed drifts slows them alike (their ratios are what the tables compare).
std::vector<Timed> InterleavedMedians(int runs,
                                      const std::vector<std::vector<std::string>>& commands);
/// True when argv runs and exits with status 0.
bool Succeeds(const std::vector<std::string>& argv);
/// This program's own path, to time it as a user runs it.
std::string SelfPath();
/// tests/bench/<name> from the current folder or beside the build folder; "" when not found.
std::string FindBenchFile(const std::string& name);

/// Section 1: ns per sample and the maximum error of every warp, in float and double.
Table WarpTable(const Context& context);
/// Section 2: histogram-versus-pdf distance of the teaser's and GGX's stages against N, and
/// the cost of drawing each at 1080p.
Table AccuracyTable(const Context& context);
/// Section 3: the quality presets, render and encode cost, size and PSNR.
Table QualityTable(const Context& context);
/// Section 4: x264 crf x preset and VP9 4:2:0 versus 4:4:4.
Table EncoderTable(const Context& context);
/// Section 5: the drawing targets: 10k dots, an SVG frame, a still and a GIF.
Table TargetTable(const Context& context);
/// Section 6: the reference scene against ffmpeg alone and matplotlib, when they are installed;
/// nullopt (with the reason on stderr) when the scene file or the tools are missing.
std::optional<Table> ReferenceTable(const Context& context);

/// Section 7: typeset labels: the teaser's TeX run on a cold cache, the cache on a warm one, a
/// frame drawn with them, and the render against --math plain.
Table MathTable(const Context& context);
/// Section 8: a scene's own warps (tests/bench/formulas.toml) beside the built-ins they copy;
/// nullopt when the file is not found.
std::optional<Table> FormulaTable(const Context& context);
/// Section 9: a frame's own cost (compose, draw, convert) for every built-in scene at 10k points
/// and 1080p, apart from the encoder.
Table FrameTable(const Context& context);

/// Every section in turn, each printed as it is done, under a header naming the machine, its
/// load average and the build; the tables, for --csv.
std::vector<Table> RunAll(const Context& context);

}  // namespace warpreel::bench
