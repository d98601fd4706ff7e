// `warpreel check [WARP...|SCENE.toml]`: the chi-square test of every warp (or the named ones,
// or a scene's own), and the pointwise test of each pdf against the map's Jacobian, as tables.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "app/commands.h"
#include "math/error.h"
#include "math/names.h"
#include "scene/load.h"
#include "stats/jacobian.h"
#include "stats/pointwise.h"
#include "stats/suite.h"

namespace warpreel {
namespace {

struct Options {
  std::vector<std::string> warps;
  std::uint64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  int resolution = 51;
};

/// Family-wise significance level of a run, Sidak-corrected per test (Mitsuba 3 uses 0.01).
constexpr double kAlpha = 0.01;

std::vector<const Warp*> SelectWarps(const std::vector<std::string>& names) {
  if (names.empty()) return {AllWarps().begin(), AllWarps().end()};
  std::vector<const Warp*> warps;
  for (const std::string& name : names) {
    const Warp* warp = FindWarp(name);
    if (!warp) {
      std::vector<std::string_view> known;
      for (const Warp* w : AllWarps()) known.push_back(w->name());
      throw UserError(fmt::format("unknown warp \"{}\"{} (`warpreel list warps` names them all)",
                                  name, DidYouMean(name, known)));
    }
    if (std::find(warps.begin(), warps.end(), warp) == warps.end()) warps.push_back(warp);
  }
  return warps;
}

bool IsScene(const std::vector<std::string>& args) {
  if (args.size() != 1) return false;
  const std::string& a = args[0];
  if (a.ends_with(".toml") || a.find('/') != std::string::npos) return true;
  std::vector<std::string> scenes = BuiltinSceneNames();
  return !FindWarp(a) && std::find(scenes.begin(), scenes.end(), a) != scenes.end();
}

/// A scene's own warps at their defaults and at every value their stages set or keyframe (the
/// stages' warps when it defines none); each setting once.
std::vector<CheckCase> SceneCases(const Scene& scene) {
  std::vector<CheckCase> cases;
  auto add = [&](const Warp* warp, const WarpParams& params) {
    for (const CheckCase& c : cases)
      if (c.warp == warp && c.params == params) return;
    cases.push_back({warp, params});
  };
  for (const auto& w : scene.warps) add(w.get(), w->defaults());
  for (const Panel& panel : scene.panels)
    for (const Stage& stage : panel.stages) {
      bool own = std::any_of(scene.warps.begin(), scene.warps.end(),
                             [&](const auto& w) { return w.get() == stage.warp; });
      if (!own && !scene.warps.empty()) continue;
      add(stage.warp, stage.params);
      for (const ParamTrack& track : stage.tracks)
        for (const Keyframe& key : track.keys) {
          WarpParams p = stage.params;
          *p.Scalar(track.name) = key.value;
          add(stage.warp, p);
        }
    }
  return cases;
}

std::string Verdict(const ChiSquareResult& result, bool expect_pass) {
  if (expect_pass) return result.passed ? "passed" : "REJECTED";
  return result.passed ? "PASSED (rejection expected)" : "rejected (expected)";
}

/// The table, its columns as wide as their widest cell.
void PrintTable(const std::vector<std::array<std::string, 8>>& rows) {
  std::array<size_t, 8> width{};
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      bool text = c < 2 || c == 7;  // warp, parameters and verdict read left to right
      line +=
          text ? fmt::format("{:<{}}", row[c], width[c]) : fmt::format("{:>{}}", row[c], width[c]);
      if (c + 1 < row.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    fmt::print("{}\n", line);
  }
}

int RunCheck(const Options& options) {
  auto start = std::chrono::steady_clock::now();
  std::optional<Scene> scene;
  std::vector<CheckCase> all;
  if (IsScene(options.warps)) {
    scene = LoadScene(options.warps[0]);
    all = SceneCases(*scene);
  } else {
    all = CheckCases(SelectWarps(options.warps));
  }
  // Chi-square needs a pdf to test; a scene's warp may state none
  std::vector<CheckCase> cases;
  for (const CheckCase& c : all)
    if (c.warp->has_pdf()) cases.push_back(c);
  ChiSquareOptions test_options;
  test_options.samples = options.samples;
  test_options.seed = options.seed;
  test_options.resolution = options.resolution;
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<ChiSquareResult> results = RunChiSquareTests(cases, test_options, kAlpha, threads);

  std::vector<std::array<std::string, 8>> rows;
  rows.push_back(
      {"warp", "parameters", "samples", "cells", "statistic", "dof", "p-value", "verdict"});
  int passed = 0, rejected_as_expected = 0;
  std::vector<std::string> notes, unexpected;
  for (size_t i = 0; i < results.size(); ++i) {
    const ChiSquareResult& r = results[i];
    bool expect_pass = !cases[i].warp->expected_to_fail_check();
    std::string label = r.params.empty() ? r.warp : r.warp + " " + r.params;
    if (r.passed == expect_pass) {
      (r.passed ? passed : rejected_as_expected)++;
    } else {
      unexpected.push_back(label);
    }
    if (!r.passed) notes.push_back(fmt::format("{}: {}", label, r.reason));
    rows.push_back({r.warp, r.params.empty() ? "-" : r.params, fmt::format("{}", r.samples),
                    r.cells ? fmt::format("{}", r.cells) : "-",
                    std::isnan(r.statistic) ? "-" : fmt::format("{:.1f}", r.statistic),
                    r.dof ? fmt::format("{}", r.dof) : "-",
                    std::isnan(r.p_value) ? "-" : fmt::format("{:.3g}", r.p_value),
                    Verdict(r, expect_pass)});
  }
  PrintTable(rows);
  if (!notes.empty()) fmt::print("\n");
  for (const std::string& note : notes) fmt::print("{}\n", note);

  // The pointwise test, where the map has a square Jacobian and the warp a pdf
  std::vector<std::array<std::string, 8>> pointwise;
  pointwise.push_back(
      {"warp", "parameters", "points", "Jacobian", "min pdf*|J|", "max pdf*|J|", "k", "verdict"});
  int pointwise_tests = 0;
  for (const CheckCase& c : all) {
    if (!c.warp->has_pdf() || !HasSquareJacobian(*c.warp)) continue;
    PointwiseResult r = PointwiseTest(*c.warp, c.params);
    ++pointwise_tests;
    bool expect_agree = !c.warp->expected_to_fail_check();
    std::string described = DescribeParams(*c.warp, c.params);
    std::string label = described.empty() ? std::string(c.warp->name())
                                          : fmt::format("{} {}", c.warp->name(), described);
    if (r.agrees == expect_agree) {
      (r.agrees ? passed : rejected_as_expected)++;
    } else {
      unexpected.push_back(label + " (pointwise)");
    }
    std::string params = DescribeParams(*c.warp, c.params);
    pointwise.push_back({std::string(c.warp->name()), params.empty() ? "-" : params,
                         fmt::format("{}", r.points), r.exact ? "exact" : "differences",
                         fmt::format("{:.9g}", r.min_ratio), fmt::format("{:.9g}", r.max_ratio),
                         r.multiplicity ? fmt::format("{}", r.multiplicity) : "-",
                         r.agrees || expect_agree ? r.verdict : r.verdict + " (expected)"});
  }
  if (pointwise_tests) {
    fmt::print(
        "\npointwise: pdf(x(u)) |J(u)| over a grid and random u (1: pdf and map agree; an "
        "integer k: a k-to-1 map)\n");
    PrintTable(pointwise);
  }
  if (scene && all.empty()) fmt::print("{}: no warp to test\n", options.warps[0]);

  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string summary =
      fmt::format("check: {} tests, {} passed", results.size() + pointwise_tests, passed);
  if (rejected_as_expected)
    summary += fmt::format(", {} rejected as expected", rejected_as_expected);
  if (!unexpected.empty()) summary += fmt::format(", {} unexpected", unexpected.size());
  summary +=
      fmt::format(" (level {:.2g} per test, Sidak for alpha {}; {:.1f} s)",
                  SidakSignificance(kAlpha, static_cast<int>(results.size())), kAlpha, seconds);
  fmt::print(stderr, "{}\n", summary);
  for (const std::string& label : unexpected)
    fmt::print(stderr, "check: unexpected verdict for {}\n", label);
  return unexpected.empty() ? 0 : 1;
}

}  // namespace

void AddCheckCommand(CLI::App& root, CommandRun& run) {
  auto opts = std::make_shared<Options>();
  auto* sub = root.add_subcommand(
      "check", "Chi-square goodness of fit of each warp's samples against its pdf, as a table");
  sub->add_option("warps", opts->warps,
                  "Warps to test (default: all, see `warpreel list warps`), or one scene: its own "
                  "warps at their defaults and keyframed values");
  sub->add_option("--samples", opts->samples, "Samples per test")
      ->check(CLI::Range(std::uint64_t{1000}, std::uint64_t{1} << 40))
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the sample streams")->capture_default_str();
  sub->add_option("--resolution", opts->resolution,
                  "Cells per axis of a planar grid; spheres use (2N+1) x N, 3D grids N/5 per axis")
      ->check(CLI::Range(3, 1001))
      ->check(CLI::Validator(
          [](const std::string& value) {
            return std::stoi(value) % 2 == 1 ? std::string() : "must be odd";
          },
          "ODD"))
      ->capture_default_str();
  sub->callback([opts, &run] { run = [opts] { return RunCheck(*opts); }; });
}

}  // namespace warpreel
