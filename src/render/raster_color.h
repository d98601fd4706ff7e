#pragma once
// How a colour channel in [0, 1] becomes a byte. The raster and the SVG writer both use it, so
// a dot's #rrggbb in the SVG is exactly the colour blended into the frame.
#include <cmath>

namespace warpreel {

/// std::lround(v) for |v| <= 1e9 (checked for every such float), without its libm call: a float
/// plus 0.5 is exact in double, and the cast truncates toward zero. The blitter rounds a few
/// numbers per dot, which with lround were 5% of its time.
inline long RoundNearest(float v) {
  const double d = v;
  return d < 0 ? -static_cast<long>(-d + 0.5) : static_cast<long>(d + 0.5);
}

/// Rounds c in [0, 1] to 0..255; out-of-range values clamp and NaN becomes 0.
inline int ColorByte(float c) {
  if (!(c > 0)) return 0;
  if (c >= 1) return 255;
  return static_cast<int>(RoundNearest(c * 255.0f));
}

}  // namespace warpreel
