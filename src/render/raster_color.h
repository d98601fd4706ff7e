#pragma once
// How a colour channel in [0, 1] becomes a byte. The raster and the SVG writer both use it, so
// a dot's #rrggbb in the SVG is exactly the colour blended into the frame.
#include <cmath>

namespace warpreel {

/// Rounds c in [0, 1] to 0..255; out-of-range values clamp and NaN becomes 0.
inline int ColorByte(float c) {
  if (!(c > 0)) return 0;
  if (c >= 1) return 255;
  return static_cast<int>(std::lround(c * 255.0f));
}

}  // namespace warpreel
