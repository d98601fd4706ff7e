#pragma once
// How a colour channel in [0, 1] becomes a byte, and the premultiplied 8-bit arithmetic the
// raster blends with. The raster and the SVG writer both quantise through ColorByte, so a dot's
// #rrggbb in the SVG is exactly the colour blended into the frame.
#include <cmath>
#include <cstdint>

#include "render/drawlist.h"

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

/// x / 255 rounded to nearest, exact for x <= 255 * 255; 16-bit, so it vectorises to pmullw.
inline std::uint16_t Div255(std::uint16_t x) {
  x += 128;
  return (x + (x >> 8)) >> 8;
}

/// c premultiplied by its alpha, as a native-endian ARGB32 word (Cairo's and the frame's
/// layout), every channel quantised by ColorByte.
inline std::uint32_t PremultipliedArgb(const Rgba& c) {
  const std::uint32_t a = ColorByte(c.a);
  const auto premultiplied = [a](float v) {
    return std::uint32_t(Div255(std::uint16_t(ColorByte(v) * a)));
  };
  return (a << 24) | (premultiplied(c.r) << 16) | (premultiplied(c.g) << 8) | premultiplied(c.b);
}

/// Premultiplied "over" of one byte: source channel s with alpha a at coverage c onto d. The
/// result stays <= 255 (the source is <= its alpha, the kept destination <= 255 - alpha), and
/// coverage 0 returns d exactly.
inline std::uint8_t OverByte(std::uint8_t d, std::uint16_t c, std::uint8_t s, std::uint8_t a) {
  const std::uint16_t keep = 255 - Div255(c * a);
  return std::uint8_t(Div255(c * s) + Div255(d * keep));
}

}  // namespace warpreel
