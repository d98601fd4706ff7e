#pragma once
// A 2D colour map on a point's uniforms (u1, u2): hue follows u1, lightness u2, in OKLab so equal
// steps in u look like equal steps in colour. Colour comes from u, never from position, so the
// eye can follow a point from stage to stage.
#include <cstddef>

#include "render/drawlist.h"

namespace warpreel {

/// OKLab (Ottosson 2020) to gamma-encoded sRGB, clamped into gamut.
Rgba OklabToSrgb(double L, double a, double b);

/// The colour of a point with uniforms (u1, u2).
Rgba ColorOfUniforms(double u1, double u2);

/// The colour of a density relative to uniform on a log scale: dark blue at 1/4 and below,
/// through grey-green at 1 (uniform), to warm yellow at 4 and above; mid-grey for NaN.
Rgba ColorOfDensity(double relative);
/// ColorOfDensity of each of relative[0..n) into out, the same floats, eight at a time where the
/// CPU runs AVX-512 (a frame coloured by density had ~2.6 ms of its own in these colours).
void ColorsOfDensity(const double* relative, std::size_t n, Rgba* out);
/// The range ColorOfDensity spans, log2 of the relative density.
inline constexpr double kDensityLog2Range = 2;

}  // namespace warpreel
