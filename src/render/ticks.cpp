#include "render/ticks.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace warpreel {
namespace {

// The first and last multiples of step in [lo, hi], forgiving rounding in the division
struct Span {
  double first, last;
  int count() const { return static_cast<int>(last - first) + 1; }
};
Span MultiplesIn(double lo, double hi, double step) {
  return {std::ceil(lo / step - 1e-9), std::floor(hi / step + 1e-9)};
}

}  // namespace

std::vector<AxisTick> NiceTicks(double lo, double hi) {
  std::vector<AxisTick> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    ticks.push_back({lo, fmt::format("{}", lo == 0 ? 0.0 : lo)});
    return ticks;
  }
  // Of the steps from a thousandth of the span to ten times it, the one whose count is nearest
  // 4 to 7 (first in, then the larger step: fewer labels fit better)
  double step = 0;
  int best = 0;
  int k0 = static_cast<int>(std::floor(std::log10(hi - lo)));
  for (int k = k0 - 3; k <= k0 + 1; ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      double candidate = m * std::pow(10.0, k);
      int n = MultiplesIn(lo, hi, candidate).count();
      int off = n < 4 ? 4 - n : (n > 7 ? n - 7 : 0);
      if (step == 0 || off <= best) step = candidate, best = off;
    }
  // Decimals: as many as the step has (0.5 one, 0.02 two, 5 and 50 none)
  int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  Span span = MultiplesIn(lo, hi, step);
  for (double i = span.first; i <= span.last; ++i) {
    double v = i == 0 ? 0.0 : i * step;  // a multiple, not a sum: no drift, and no -0
    ticks.push_back({v, fmt::format("{:.{}f}", v, decimals)});
  }
  return ticks;
}

}  // namespace warpreel
