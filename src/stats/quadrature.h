#pragma once
// The integral of a density over one cell of the chi-square grid, accurate far below the noise of
// the cell's count: nested adaptive Gauss-Kronrod, with the edges of the density's support split
// off along the innermost axis so that each piece is smooth.
#include <functional>

#include "math/vecmath.h"

namespace warpreel {

/// The integral of f over the box [lo, hi] in 2 or 3 dimensions (lo.z and hi.z unused in 2D), f
/// smooth except where it switches between zero and non-zero. `unit` is the probability of one
/// sample (1 / the sample count): the accuracy asked for is a small fraction of a count's noise.
double IntegrateBox(const std::function<double(const Vec3&)>& f, const Vec3& lo, const Vec3& hi,
                    int dims, double unit);

}  // namespace warpreel
