// `warpreel bench`: a scene's own warps beside the built-ins they copy (tests/bench/formulas.toml:
// cosine_hemisphere and ggx_ndf written as formulas), per sample and per derived density.
#include <fmt/format.h>

#include "bench/bench.h"
#include "math/error.h"
#include "math/rng.h"
#include "scene/load.h"
#include "stats/jacobian.h"

namespace warpreel::bench {
namespace {

volatile double g_formula_sink = 0;

/// Best-of seconds for f over every u, per u, in ns.
template <typename F>
double NsPer(int repeats, const std::vector<double>& u, F&& f) {
  const std::size_t n = u.size() / 4;
  double best = BestOf(repeats, [&] {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += f(std::span<const double>(&u[4 * i], 4));
    g_formula_sink = g_formula_sink + sum;
  });
  return best / static_cast<double>(n) * 1e9;
}

}  // namespace

std::optional<Table> FormulaTable(const Context& context) {
  std::string path = FindBenchFile("formulas.toml");
  if (path.empty()) {
    fmt::print(stderr, "bench: tests/bench/formulas.toml not found; skipping the formula table\n");
    return std::nullopt;
  }
  Scene scene = LoadScene(path);
  Table table;
  table.id = "formulas";
  table.title = "A scene's own warps (formulas, muparser) beside the built-ins they copy, double";
  table.columns = {"warp",    "as", "ns/sample", "x built-in", "ns density", "10k densities ms",
                   "Jacobian"};
  const int n = context.quick ? 20000 : 100000, repeats = context.quick ? 3 : 7;
  std::vector<double> u(static_cast<std::size_t>(n) * 4);
  Pcg32 rng(7);
  for (double& x : u) x = rng.NextDouble();
  const std::vector<double> u10k(u.begin(), u.begin() + 4 * std::min(n, 10000));
  for (auto [own, builtin] :
       {std::pair{"cosine_formula", "cosine_hemisphere"}, std::pair{"ggx_formula", "ggx_ndf"}}) {
    const Warp* formula = nullptr;
    for (const auto& w : scene.warps)
      if (w->name() == own) formula = w.get();
    const Warp* native = FindWarp(builtin);
    if (!formula || !native) throw UserError(fmt::format("{}: no warp {}", path, own));
    double base = 0;
    for (const Warp* w : {native, formula}) {
      const WarpParams params = w->defaults();
      double ns = NsPer(repeats, u, [&](std::span<const double> ui) {
        Vec3 x = w->sample(ui, params);
        return x.x + x.y + x.z;
      });
      double density = NsPer(repeats, u10k, [&](std::span<const double> ui) {
        return DensityFromMap(*w, params, ui).density;
      });
      if (w == native) base = ns;
      table.rows.push_back({Label(std::string(builtin)),
                            Label(w == native ? "built-in" : "formula"), Number(ns, "{:.1f}"),
                            Number(ns / base, "{:.2f}"), Number(density, "{:.0f}"),
                            Number(density * 1e4 / 1e6, "{:.2f}"),
                            Label(w == native ? "exact (dual numbers)" : "central differences")});
    }
  }
  table.notes.push_back(
      "(the formula's density takes 9 evaluations of its map per point: central differences at two "
      "steps, for the error estimate and the branch test)");
  return table;
}

}  // namespace warpreel::bench
