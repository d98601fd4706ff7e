#pragma once
// A 2D colour map on a point's uniforms (u1, u2): hue follows u1, lightness u2, in OKLab so equal
// steps in u look like equal steps in colour. Colour comes from u, never from position, so the
// eye can follow a point from stage to stage.
#include "render/drawlist.h"

namespace warpreel {

/// OKLab (Ottosson 2020) to gamma-encoded sRGB, clamped into gamut.
Rgba OklabToSrgb(double L, double a, double b);

/// The colour of a point with uniforms (u1, u2).
Rgba ColorOfUniforms(double u1, double u2);

}  // namespace warpreel
