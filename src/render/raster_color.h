#pragma once
// How a colour channel in [0, 1] becomes a byte, and the premultiplied 8-bit arithmetic the
// raster blends with. The raster and the SVG writer both quantise through ColorByte, so a dot's
// #rrggbb in the SVG is exactly the colour blended into the frame.
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__)
#include <emmintrin.h>
#endif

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

/// The premultiplied ARGB32 word Cairo composites for the colour SetSourceColor(c) sets: Cairo
/// premultiplies the channels (bytes over 255, in double) and rounds them to 16 bits, and pixman
/// keeps each one's high byte, so a channel can be one less than PremultipliedArgb's (19,388 of
/// the 65,536 channel and alpha pairs). A test compares it with Cairo's paint for every pair.
inline std::uint32_t CairoSolidArgb(const Rgba& c) {
  const double a = ColorByte(c.a) / 255.0;
  const auto high_byte = [](double v) {
    return std::uint32_t(static_cast<std::uint16_t>(v * 65535.0 + 0.5)) >> 8;
  };
  const auto channel = [&](float v) { return high_byte(ColorByte(v) / 255.0 * a); };
  return (high_byte(a) << 24) | (channel(c.r) << 16) | (channel(c.g) << 8) | channel(c.b);
}

/// PremultipliedArgb, the four ColorBytes in SSE2 (baseline on x86-64): the same float products,
/// clamped as ColorByte clamps (max with 0 first, which turns NaN into 0), rounded through
/// double as RoundNearest rounds them. The dot blitter converts a colour per dot.
inline std::uint32_t PremultipliedArgbFast(const Rgba& c) {
#if defined(__x86_64__)
  static_assert(sizeof(Rgba) == 4 * sizeof(float));
  __m128 v = _mm_mul_ps(_mm_loadu_ps(&c.r), _mm_set1_ps(255.0f));
  v = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(255.0f));
  const __m128d half = _mm_set1_pd(0.5);
  const __m128i rg = _mm_cvttpd_epi32(_mm_add_pd(_mm_cvtps_pd(v), half));
  const __m128i ba = _mm_cvttpd_epi32(_mm_add_pd(_mm_cvtps_pd(_mm_movehl_ps(v, v)), half));
  const std::uint32_t a = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(ba, 4)));
  const auto premultiplied = [a](__m128i x) {
    return std::uint32_t(Div255(std::uint16_t(std::uint32_t(_mm_cvtsi128_si32(x)) * a)));
  };
  return (a << 24) | (premultiplied(rg) << 16) | (premultiplied(_mm_srli_si128(rg, 4)) << 8) |
         premultiplied(ba);
#else
  return PremultipliedArgb(c);
#endif
}

/// Premultiplied "over" of one byte: source channel s with alpha a at coverage c onto d. The
/// result stays <= 255 (the source is <= its alpha, the kept destination <= 255 - alpha), and
/// coverage 0 returns d exactly.
inline std::uint8_t OverByte(std::uint8_t d, std::uint16_t c, std::uint8_t s, std::uint8_t a) {
  const std::uint16_t keep = 255 - Div255(c * a);
  return std::uint8_t(Div255(c * s) + Div255(d * keep));
}

/// OverByte's terms for one coverage c of the premultiplied colour argb, which do not depend on
/// the pixel: OverByte(d, c, s_k, a) is share[k] + Div255(d * keep) for the k-th byte in memory.
struct OverTerms {
  std::uint16_t keep;
  std::uint8_t share[4];
};
inline OverTerms TermsOf(std::uint8_t c, std::uint32_t argb) {
  std::uint8_t channel[4];
  std::memcpy(channel, &argb, 4);
  OverTerms terms{static_cast<std::uint16_t>(255 - Div255(c * (argb >> 24))), {}};
  for (int k = 0; k < 4; ++k) terms.share[k] = static_cast<std::uint8_t>(Div255(c * channel[k]));
  return terms;
}

}  // namespace warpreel
