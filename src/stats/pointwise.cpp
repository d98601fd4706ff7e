#include "stats/pointwise.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "math/rng.h"
#include "stats/jacobian.h"

namespace warpreel {

PointwiseResult PointwiseTest(const Warp& warp, const WarpParams& params, int grid, int random,
                              std::uint64_t seed) {
  PointwiseResult out;
  const int d = warp.dimension();
  struct Sample {
    std::array<double, 4> u;
    double ratio, tolerance;
  };
  std::vector<Sample> samples;
  auto take = [&](const std::array<double, 4>& u) {
    MapDensity m = DensityFromMap(warp, params, u);
    if (m.straddles || !std::isfinite(m.density) || !(m.density > 0)) {
      ++out.skipped;
      return;
    }
    out.exact = m.exact;
    Vec3 x = warp.sample(std::span<const double>(u.data(), 4), params);
    double ratio = warp.pdf(x, params) / m.density;
    double tolerance = std::max(warp.density_tolerance(),
                                m.exact ? 1e-9 : std::max(1e-5, 10 * m.error / m.density));
    samples.push_back({u, ratio, tolerance});
  };
  std::array<int, 3> i{};
  for (;;) {
    std::array<double, 4> u{0.5, 0.5, 0.5, 0.5};
    for (int k = 0; k < d && k < 3; ++k) u[k] = (i[k] + 0.5) / grid;
    take(u);
    int k = 0;
    while (k < d && k < 3 && ++i[k] == grid) i[k++] = 0;
    if (k == std::min(d, 3)) break;
  }
  Pcg32 rng(seed);
  for (int n = 0; n < random; ++n) {
    std::array<double, 4> u{};
    for (double& v : u) v = rng.NextDouble();
    take(u);
  }
  out.points = static_cast<int>(samples.size());
  if (samples.empty()) {
    out.verdict = "no point where the map's density could be taken";
    return out;
  }
  std::vector<double> ratios;
  for (const Sample& s : samples) ratios.push_back(s.ratio);
  auto [lo, hi] = std::minmax_element(ratios.begin(), ratios.end());
  out.min_ratio = *lo, out.max_ratio = *hi;
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  const double median = ratios[ratios.size() / 2];
  const double k = std::max(1.0, std::round(median));
  bool all = std::isfinite(median);
  for (const Sample& s : samples) {
    double deviation = std::isfinite(s.ratio) ? std::abs(s.ratio - k) / k : INFINITY;
    if (deviation > s.tolerance) all = false;
    if (!(deviation <= out.worst)) out.worst = deviation, out.worst_u = s.u;
  }
  out.agrees = all;
  out.multiplicity = all ? static_cast<int>(k) : 0;
  std::string u_text;
  for (int n = 0; n < d; ++n) u_text += fmt::format("{}{:.6g}", n ? ", " : "", out.worst_u[n]);
  if (all && k == 1)
    out.verdict = "pdf and map agree";
  else if (all)
    out.verdict = fmt::format("a {}-to-1 map (pdf right)", k);
  else
    out.verdict = fmt::format(
        "the pdf does not match the map: pdf * |J| ranges over [{:.6g}, {:.6g}], worst at u = ({})",
        out.min_ratio, out.max_ratio, u_text);
  return out;
}

}  // namespace warpreel
