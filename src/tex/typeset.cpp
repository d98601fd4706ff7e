#include "tex/typeset.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "math/error.h"
#include "tex/latex.h"
#include "tex/svg_outline.h"

namespace warpreel::tex {
namespace {

// dvisvgm draws every glyph as a path and reads no special: PostScript specials would start
// Ghostscript on the scene's code, and the others could pull files into the page
const std::vector<std::string> kDvisvgmFlags = {
    "--no-fonts", "--no-specials", "--no-mktexmf",        "--cache=none",
    "--page=1-",  "--verbosity=3", "--output=page-%p.svg"};
constexpr double kBigPointsPerPoint = 72.0 / 72.27;
constexpr double kEmPoints = 10;  // article's text size: the em the outlines are measured in

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// The environment of both tools: no file read outside the folder and the TeX tree, none written
/// outside the folder, no shell, no font made by running Metafont, and nothing of the user's.
std::vector<std::string> SandboxEnvironment(const std::string& folder) {
  const char* path = std::getenv("PATH");
  return {"PATH=" + std::string(path ? path : "/usr/bin:/bin"),
          "HOME=" + folder,
          "TEXMFVAR=" + folder + "/texmf-var",
          "TEXMFCONFIG=" + folder + "/texmf-config",
          "TEXMFOUTPUT=" + folder,
          "openin_any=p",
          "openout_any=p",
          "shell_escape=f",
          "MKTEXTFM=0",
          "MKTEXPK=0",
          "MKTEXMF=0",
          "MKTEXTEX=0",
          "MKTEXFMT=0",
          "max_print_line=10000",
          "error_line=254",
          "half_error_line=238",
          "LC_ALL=C"};
}

struct Tools {
  std::string latex, dvisvgm;  ///< paths, "" when not installed
  std::string versions;        ///< both tools' version lines, part of every key
};

/// An executable's identity without running it: where it resolves to, its size and its time.
std::string Identity(const std::string& program) {
  std::error_code ec;
  const std::string real = std::filesystem::canonical(program, ec).string();
  struct stat st;
  if (ec || stat(real.c_str(), &st) != 0) return program;
  return fmt::format("{}:{}:{}.{}:{}", real, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec,
                     st.st_ino);
}

std::string FirstLine(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

/// The versions, asked of the tools only when they changed since the cache last saw them; without
/// them, the versions the cache saw last (so a cached scene renders on a machine without TeX).
Tools FindTools(const FormulaCache& cache, const Limits& limits, TypesetCounts& counts) {
  Tools tools{FindProgram("latex"), FindProgram("dvisvgm"), ""};
  if (tools.latex.empty() || tools.dvisvgm.empty()) {
    tools.versions = cache.load_note("tools-last").value_or("");
    return tools;
  }
  const std::string note =
      "tools-" + HashHex(Identity(tools.latex) + "\n" + Identity(tools.dvisvgm));
  if (std::optional<std::string> seen = cache.load_note(note)) {
    tools.versions = *seen;
  } else {
    TempFolder folder;
    const std::vector<std::string> env = SandboxEnvironment(folder.path());
    const auto version = [&](const std::string& program) {
      ++counts.processes;
      RunSandboxed({program, "--version"}, env, folder.path(), "version.txt", limits);
      return FirstLine(ReadFile(folder.path() + "/version.txt"));
    };
    tools.versions = version(tools.latex) + "\n" + version(tools.dvisvgm) + "\n";
    cache.store_note(note, tools.versions);
  }
  // (rewritten only when it changes: replacing a file made the render's first thread wait on the
  // disk, 1-5 ms, for the old one's blocks to be discarded)
  if (cache.load_note("tools-last") != tools.versions)
    cache.store_note("tools-last", tools.versions);
  return tools;
}

std::string Key(const std::string& formula, const Tools& tools) {
  std::string flags;
  for (const std::string& f : kDvisvgmFlags) flags += f + " ";
  return HashHex(
      fmt::format("{}{}\n{}\n{}\n{}", kEntryVersion, kPreamble, tools.versions, flags, formula));
}

[[noreturn]] void FailIn(const FormulaSource& f, const std::string& what) {
  throw UserError(fmt::format("{}: in label: {}", f.where, what));
}

/// Sets the formulas in one latex run and one dvisvgm run; throws for the first that fails.
std::vector<Formula> RunTex(const std::vector<const FormulaSource*>& formulas, const Tools& tools,
                            const Limits& limits, TypesetCounts& counts) {
  TempFolder folder;
  std::vector<std::string> sources;
  for (const FormulaSource* f : formulas) sources.push_back(f->tex);
  {
    std::ofstream out(folder.path() + "/formulas.tex", std::ios::binary);
    out << Document(sources);
  }
  const std::vector<std::string> env = SandboxEnvironment(folder.path());
  const int count = static_cast<int>(formulas.size());
  ++counts.processes;
  const RunResult latex = RunSandboxed(
      {tools.latex, "-no-shell-escape", "-interaction=batchmode", "-halt-on-error", "formulas.tex"},
      env, folder.path(), "latex.out", limits);
  const std::string log = ReadFile(folder.path() + "/formulas.log");
  const std::optional<TexError> error = ReadFirstError(log, count);
  const std::vector<std::optional<BoxSize>> sizes = ReadBoxSizes(log, count);
  int last_set = 0;
  while (last_set < count && sizes[last_set]) ++last_set;
  const FormulaSource& culprit =
      *formulas[std::min(error && error->formula >= 0 ? error->formula : last_set, count - 1)];
  if (latex.timed_out || (!latex.exited && !error))
    FailIn(culprit, latex.timed_out
                        ? fmt::format("TeX did not finish in {} s (a loop?)", limits.wall_seconds)
                        : "TeX ran out of its time, memory or file size limit (a loop?)");
  if (error) {
    std::string what = error->message;
    if (!error->context.empty()) what += fmt::format(" at \"{}\"", error->context);
    FailIn(culprit, what + fmt::format(" in ${}$", culprit.tex));
  }
  if (!latex.ok() || last_set < count) FailIn(culprit, "TeX set no page for this formula");

  ++counts.processes;
  std::vector<std::string> argv{tools.dvisvgm};
  argv.insert(argv.end(), kDvisvgmFlags.begin(), kDvisvgmFlags.end());
  argv.push_back("formulas.dvi");
  const RunResult svg = RunSandboxed(argv, env, folder.path(), "dvisvgm.out", limits);
  if (!svg.ok())
    throw UserError(fmt::format("{}: in label: dvisvgm failed on the formulas: {}",
                                formulas[0]->where,
                                FirstLine(ReadFile(folder.path() + "/dvisvgm.out"))));
  // page-%p.svg pads the number to the width of the last page's
  std::map<int, std::string> pages;
  for (const auto& entry : std::filesystem::directory_iterator(folder.path())) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("page-") && name.ends_with(".svg"))
      pages[std::atoi(name.c_str() + 5)] = entry.path().string();
  }
  std::vector<Formula> out;
  for (int k = 0; k < count; ++k) {
    if (!pages.count(k + 1)) FailIn(*formulas[k], "dvisvgm wrote no page for this formula");
    const BoxSize& box = *sizes[k];
    const double em = kEmPoints * kBigPointsPerPoint, baseline = box.height * kBigPointsPerPoint;
    Formula f{{}, box.width / kEmPoints, box.height / kEmPoints, box.depth / kEmPoints};
    // From the page's big points, origin at the box's top left, to ems from the baseline's start
    for (Path& p : ParseDvisvgmPage(ReadFile(pages[k + 1]))) {
      for (Vec2& q : p.points) q = {q.x / em, (q.y - baseline) / em};
      f.outlines.push_back(std::move(p));
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

std::vector<Formula> TypesetFormulas(const std::vector<FormulaSource>& formulas,
                                     const TypesetOptions& options, TypesetCounts* counts_out) {
  TypesetCounts own;
  TypesetCounts& counts = counts_out ? *counts_out : own;
  counts = {};
  for (const FormulaSource& f : formulas)
    if (f.tex.size() > kMaxFormulaBytes)
      FailIn(f, fmt::format("a formula of {} bytes is longer than the {} bytes allowed",
                            f.tex.size(), kMaxFormulaBytes));
  std::vector<Formula> out(formulas.size());
  if (formulas.empty()) return out;
  const FormulaCache cache(options.cache_folder);
  const Tools tools = FindTools(cache, options.limits, counts);
  // Each distinct formula once: from the cache, or on the TeX run's list
  std::map<std::string, std::vector<std::size_t>> uses;
  std::vector<const FormulaSource*> missing;
  std::vector<std::string> missing_keys;
  for (std::size_t i = 0; i < formulas.size(); ++i) {
    std::vector<std::size_t>& at = uses[formulas[i].tex];
    at.push_back(i);
    if (at.size() > 1) continue;
    const std::string key = Key(formulas[i].tex, tools);
    if (std::optional<Formula> f = tools.versions.empty() ? std::nullopt : cache.load(key)) {
      out[i] = std::move(*f);
      ++counts.cached;
    } else {
      missing.push_back(&formulas[i]);
      missing_keys.push_back(key);
    }
  }
  if (!missing.empty()) {
    if (tools.latex.empty() || tools.dvisvgm.empty())
      throw UserError(fmt::format(
          "{}: the scene has TeX math, and typesetting it needs latex and dvisvgm: install {} "
          "(sudo apt-get install --no-install-recommends {}), or draw the TeX as text with "
          "--math plain",
          missing[0]->where, kTexPackages, kTexPackages));
    std::vector<Formula> set = RunTex(missing, tools, options.limits, counts);
    for (std::size_t k = 0; k < missing.size(); ++k) {
      cache.store(missing_keys[k], set[k]);
      out[static_cast<std::size_t>(missing[k] - formulas.data())] = std::move(set[k]);
      ++counts.typeset;
    }
  }
  for (const auto& [tex, at] : uses)
    for (std::size_t k = 1; k < at.size(); ++k) out[at[k]] = out[at[0]];
  return out;
}

}  // namespace warpreel::tex
