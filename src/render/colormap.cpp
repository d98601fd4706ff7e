#include "render/colormap.h"

#include <algorithm>
#include <cmath>

#include "math/vecmath.h"

namespace warpreel {
namespace {

double EncodeSrgb(double linear) {
  linear = std::clamp(linear, 0.0, 1.0);
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
}

}  // namespace

Rgba OklabToSrgb(double L, double a, double b) {
  double l = L + 0.3963377774 * a + 0.2158037573 * b;
  double m = L - 0.1055613458 * a - 0.0638541728 * b;
  double s = L - 0.0894841775 * a - 1.2914855480 * b;
  l = l * l * l, m = m * m * m, s = s * s * s;
  double r = 4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s;
  double g = -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s;
  double bl = -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s;
  return {static_cast<float>(EncodeSrgb(r)), static_cast<float>(EncodeSrgb(g)),
          static_cast<float>(EncodeSrgb(bl)), 1.0f};
}

Rgba ColorOfDensity(double relative) {
  if (!(relative > 0)) return {0.45f, 0.45f, 0.45f, 1.0f};
  // t in [0, 1] over log2 in [-2, 2]; lightness and hue both move, so the scale reads in grey too
  double t = std::clamp(std::log2(relative) / (2 * kDensityLog2Range) + 0.5, 0.0, 1.0);
  double hue = 2 * Pi<double> * (0.70 - 0.58 * t);
  double L = 0.42 + 0.50 * t;
  double chroma = 0.13 + 0.04 * std::abs(t - 0.5);
  return OklabToSrgb(L, chroma * std::cos(hue), chroma * std::sin(hue));
}

Rgba ColorOfUniforms(double u1, double u2) {
  // Hue sweeps 300 degrees of the circle (not 360, so u1 = 0 and u1 = 1 stay apart)
  double hue = 2 * Pi<double> * (0.08 + 0.83 * u1);
  double L = 0.56 + 0.30 * u2;
  double chroma = 0.155 - 0.05 * std::abs(u2 - 0.5);
  return OklabToSrgb(L, chroma * std::cos(hue), chroma * std::sin(hue));
}

}  // namespace warpreel
