#pragma once
// Axis ticks at round numbers: steps of 1, 2 or 5 times a power of ten, labelled with as many
// decimals as the step needs.
#include <string>
#include <vector>

namespace warpreel {

struct AxisTick {
  double value = 0;
  std::string text;
};

/// Ticks inside [lo, hi]: the largest step of 1, 2 or 5 × 10^k that gives 4 to 7 of them (the
/// nearest count to that where none does), each labelled with the step's decimals ("0.5", "1.0",
/// never "-0.0"). A range of one value gets one tick at it; a range that is not finite, none.
std::vector<AxisTick> NiceTicks(double lo, double hi);

}  // namespace warpreel
