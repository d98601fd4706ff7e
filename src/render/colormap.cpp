#include "render/colormap.h"

#include <algorithm>
#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "math/vecmath.h"
#include "pixels/cpu.h"

namespace warpreel {
namespace {

// OKLab to linear sRGB (Ottosson 2020): (L, a, b) to the cone responses' cube roots, then the
// cubes to red, green and blue. Both the scalar and the vector path take these, term by term in
// this order.
constexpr double kLmsOfLab[3][2] = {
    {0.3963377774, 0.2158037573}, {-0.1055613458, -0.0638541728}, {-0.0894841775, -1.2914855480}};
constexpr double kRgbOfLms[3][3] = {{4.0767416621, -3.3077115913, 0.2309699292},
                                    {-1.2684380046, 2.6097574011, -0.3413193965},
                                    {-0.0041960863, -0.7034186147, 1.7076147010}};

double EncodeSrgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

}  // namespace

Rgba OklabToSrgb(double L, double a, double b) {
  // (L - k a as L + (-k) a: the same double)
  double lms[3];
  for (int i = 0; i < 3; ++i) {
    const double c = L + kLmsOfLab[i][0] * a + kLmsOfLab[i][1] * b;
    lms[i] = c * c * c;
  }
  float rgb[3];
  for (int i = 0; i < 3; ++i)
    rgb[i] = static_cast<float>(
        EncodeSrgb(kRgbOfLms[i][0] * lms[0] + kRgbOfLms[i][1] * lms[1] + kRgbOfLms[i][2] * lms[2]));
  return {rgb[0], rgb[1], rgb[2], 1.0f};
}

namespace {

constexpr Rgba kNoDensity = {0.45f, 0.45f, 0.45f, 1.0f};

// t in [0, 1] over log2 in [-2, 2]; lightness and hue both move, so the scale reads in grey too
double ScaleOf(double relative) {
  return std::clamp(std::log2(relative) / (2 * kDensityLog2Range) + 0.5, 0.0, 1.0);
}

// Along the scale: hue = 2 pi (kHue0 - kHueSpan t), lightness kL0 + kLSpan t, chroma
// kChroma0 + kChromaSpan |t - 1/2|
constexpr double kHue0 = 0.70, kHueSpan = 0.58, kL0 = 0.42, kLSpan = 0.50, kChroma0 = 0.13,
                 kChromaSpan = 0.04;

Rgba ColorOfScale(double t) {
  double hue = 2 * Pi<double> * (kHue0 - kHueSpan * t);
  double L = kL0 + kLSpan * t;
  double chroma = kChroma0 + kChromaSpan * std::abs(t - 0.5);
  return OklabToSrgb(L, chroma * std::cos(hue), chroma * std::sin(hue));
}

#ifdef WARPREEL_AVX512
// GCC 12's float intrinsics start from _mm512_undefined_pd(), which -Wmaybe-uninitialized takes
// for a read of an uninitialised value (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// glibc's vector sine, cosine and power (libmvec, the AVX-512 variants), within 4 ulps of the
// exact values, as scalar glibc is within 1: the two paths differ by a few ulps of a double where
// the result needs the float's 24 bits.
extern "C" {
WARPREEL_AVX512 __m512d _ZGVeN8v_cos(__m512d);
WARPREEL_AVX512 __m512d _ZGVeN8v_sin(__m512d);
WARPREEL_AVX512 __m512d _ZGVeN8vv_pow(__m512d, __m512d);
}

/// EncodeSrgb of eight linear values x as floats, where each lies within e of what the scalar
/// path computes for it. A lane whose float could differ from the scalar path's (its interval
/// straddles the clamp, the knee or a rounding boundary of the float) is cleared in ok.
WARPREEL_AVX512 __m256 EncodeSrgbAvx512(__m512d x, __m512d e, __mmask8& ok) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d knee = _mm512_set1_pd(0.0031308);
  const __m512d lo = _mm512_sub_pd(x, e), hi = _mm512_add_pd(x, e);
  // Both paths take the same branch: clamped to 0 or to 1, the linear part, or the power
  const __mmask8 below = _mm512_cmp_pd_mask(hi, zero, _CMP_LE_OQ);
  const __mmask8 above = _mm512_cmp_pd_mask(lo, one, _CMP_GE_OQ);
  const __mmask8 linear =
      _mm512_cmp_pd_mask(lo, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(hi, knee, _CMP_LE_OQ);
  const __mmask8 power =
      _mm512_cmp_pd_mask(lo, knee, _CMP_GT_OQ) & _mm512_cmp_pd_mask(hi, one, _CMP_LE_OQ);
  ok &= below | above | linear | power;
  const __m512d xc = _mm512_min_pd(_mm512_max_pd(x, zero), one);
  const __m512d p = _mm512_set1_pd(1 / 2.4);
  const __m512d y = _ZGVeN8vv_pow(_mm512_mask_blend_pd(power, one, xc), p);
  const __m512d v_pow =
      _mm512_sub_pd(_mm512_mul_pd(_mm512_set1_pd(1.055), y), _mm512_set1_pd(0.055));
  // y moves by p y / x per unit of x, and each pow is within a few ulps of y: bounded by 16 ulps
  // here; the last multiply and subtraction round twice in each path
  const __m512d ey = _mm512_add_pd(_mm512_mul_pd(_mm512_mul_pd(p, _mm512_div_pd(y, xc)),
                                                 _mm512_mul_pd(e, _mm512_set1_pd(1.0625))),
                                   _mm512_mul_pd(y, _mm512_set1_pd(0x1p-48)));
  const __m512d ev_pow =
      _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(1.0625), ey), _mm512_set1_pd(0x1p-50));
  const __m512d v_linear = _mm512_mul_pd(_mm512_set1_pd(12.92), xc);
  const __m512d ev_linear =
      _mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(13.0), e), _mm512_set1_pd(0x1p-50));
  // A clamped lane is exact: the scalar path's value of 0 or 1
  const __m512d v_one = _mm512_sub_pd(_mm512_set1_pd(1.055), _mm512_set1_pd(0.055));
  __m512d v = _mm512_mask_blend_pd(power, v_linear, v_pow);
  __m512d ev = _mm512_mask_blend_pd(power, ev_linear, ev_pow);
  v = _mm512_mask_blend_pd(above, _mm512_mask_blend_pd(below, v, zero), v_one);
  ev = _mm512_mask_blend_pd(below | above, ev, zero);
  const __m256 f_lo = _mm512_cvtpd_ps(_mm512_sub_pd(v, ev));
  const __m256 f_hi = _mm512_cvtpd_ps(_mm512_add_pd(v, ev));
  ok &= _mm256_cmp_ps_mask(f_lo, f_hi, _CMP_EQ_OQ);
  return _mm512_cvtpd_ps(v);
}

/// ColorOfScale for eight scales at a time; returns how many it coloured (a multiple of 8). The
/// operations are ColorOfScale's in its order (this file is compiled without fused multiply-adds),
/// so hue, lightness and chroma are the same doubles; the sine and cosine differ from the scalar
/// path's by a few ulps, which the products and cubes carry to the linear RGB values: well
/// within 2^-40 of them (|a|, |b| <= 0.15, the cubes' arguments below 1.2, the mixes' weights
/// below 8). A lane that EncodeSrgbAvx512 cannot decide takes the scalar path.
WARPREEL_AVX512 std::size_t ColorsOfScaleAvx512(const double* t, std::size_t n, Rgba* out) {
  const __m512d two_pi = _mm512_set1_pd(2 * Pi<double>);
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m512d tv = _mm512_loadu_pd(t + i);
    const __m512d hue = _mm512_mul_pd(
        two_pi, _mm512_sub_pd(_mm512_set1_pd(kHue0), _mm512_mul_pd(_mm512_set1_pd(kHueSpan), tv)));
    const __m512d L = _mm512_add_pd(_mm512_set1_pd(kL0), _mm512_mul_pd(_mm512_set1_pd(kLSpan), tv));
    const __m512d chroma =
        _mm512_add_pd(_mm512_set1_pd(kChroma0),
                      _mm512_mul_pd(_mm512_set1_pd(kChromaSpan),
                                    _mm512_abs_pd(_mm512_sub_pd(tv, _mm512_set1_pd(0.5)))));
    const __m512d a = _mm512_mul_pd(chroma, _ZGVeN8v_cos(hue));
    const __m512d b = _mm512_mul_pd(chroma, _ZGVeN8v_sin(hue));
    __m512d lms[3];
    for (int c = 0; c < 3; ++c) {
      const __m512d root =
          _mm512_add_pd(_mm512_add_pd(L, _mm512_mul_pd(_mm512_set1_pd(kLmsOfLab[c][0]), a)),
                        _mm512_mul_pd(_mm512_set1_pd(kLmsOfLab[c][1]), b));
      lms[c] = _mm512_mul_pd(_mm512_mul_pd(root, root), root);
    }
    const __m512d e = _mm512_set1_pd(0x1p-40);
    __mmask8 ok = 0xFF;
    alignas(32) float channel[3][8];
    for (int c = 0; c < 3; ++c) {
      const __m512d linear =
          _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_set1_pd(kRgbOfLms[c][0]), lms[0]),
                                      _mm512_mul_pd(_mm512_set1_pd(kRgbOfLms[c][1]), lms[1])),
                        _mm512_mul_pd(_mm512_set1_pd(kRgbOfLms[c][2]), lms[2]));
      _mm256_store_ps(channel[c], EncodeSrgbAvx512(linear, e, ok));
    }
    for (int k = 0; k < 8; ++k)
      out[i + k] = ok >> k & 1 ? Rgba{channel[0][k], channel[1][k], channel[2][k], 1.0f}
                               : ColorOfScale(t[i + k]);
  }
  return i;
}
#pragma GCC diagnostic pop
#endif

}  // namespace

Rgba ColorOfDensity(double relative) {
  if (!(relative > 0)) return kNoDensity;
  return ColorOfScale(ScaleOf(relative));
}

void ColorsOfDensity(const double* relative, std::size_t n, Rgba* out) {
  std::size_t done = 0;
#ifdef WARPREEL_AVX512
  if (cpu::HasAvx512()) {
    // The scales first (a log2 each, as ColorOfDensity takes it), then the colours in vectors;
    // densities without a colour get theirs after
    constexpr std::size_t kBlock = 256;
    double t[kBlock];
    for (std::size_t from = 0; from < n; from += kBlock) {
      const std::size_t count = std::min(kBlock, n - from);
      for (std::size_t k = 0; k < count; ++k)
        t[k] = relative[from + k] > 0 ? ScaleOf(relative[from + k]) : 0.0;
      std::size_t colored = ColorsOfScaleAvx512(t, count, out + from);
      for (std::size_t k = colored; k < count; ++k) out[from + k] = ColorOfScale(t[k]);
      for (std::size_t k = 0; k < count; ++k)
        if (!(relative[from + k] > 0)) out[from + k] = kNoDensity;
    }
    done = n;
  }
#endif
  for (std::size_t i = done; i < n; ++i) out[i] = ColorOfDensity(relative[i]);
}

Rgba ColorOfUniforms(double u1, double u2) {
  // Hue sweeps 300 degrees of the circle (not 360, so u1 = 0 and u1 = 1 stay apart)
  double hue = 2 * Pi<double> * (0.08 + 0.83 * u1);
  double L = 0.56 + 0.30 * u2;
  double chroma = 0.155 - 0.05 * std::abs(u2 - 0.5);
  return OklabToSrgb(L, chroma * std::cos(hue), chroma * std::sin(hue));
}

}  // namespace warpreel
