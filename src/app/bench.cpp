// warpreel bench: the speed-versus-accuracy tables, measured in this run on this machine
// (src/bench), printed and, with --csv, written as one file.
#include <memory>

#include <fmt/format.h>

#include "app/commands.h"
#include "app/output.h"
#include "bench/bench.h"

namespace warpreel {
namespace {

struct BenchOptions {
  bool quick = false;
  std::string csv;
  std::string only;
};

int Run(const BenchOptions& o) {
  std::vector<bench::Table> tables = bench::RunAll(bench::Context{o.quick, o.only});
  if (!o.csv.empty()) {
    WriteFileAtomically(o.csv, bench::Csv(tables));
    fmt::print(stderr, "wrote {}\n", o.csv);
  }
  return 0;
}

}  // namespace

void AddBenchCommand(CLI::App& root, CommandRun& run) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* cmd = root.add_subcommand(
      "bench", "measure speed against accuracy: warps, point counts, presets, encoders");
  cmd->add_flag("--quick", o->quick, "fewer samples, frames and settings: under a minute");
  cmd->add_option("--csv", o->csv, "also write every cell as CSV: table,row,column,value")
      ->type_name("FILE");
  cmd->add_option("--only", o->only,
                  "one section: warps, accuracy, quality, encoder, targets, reference, math, "
                  "formulas, frames")
      ->check(CLI::IsMember({"warps", "accuracy", "quality", "encoder", "targets", "reference",
                             "math", "formulas", "frames"}));
  cmd->callback([o, &run] { run = [o] { return Run(*o); }; });
}

}  // namespace warpreel
