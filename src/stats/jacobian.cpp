#include "stats/jacobian.h"

#include <cmath>
#include <limits>

namespace warpreel {
namespace {

bool IsVolume(Domain d) {
  return d == Domain::Cube || d == Domain::Space;
}

/// The step of a central difference in double: about cbrt(eps), where the truncation error
/// (h^2 f''') and the rounding error (eps f / h) balance.
constexpr double kStep = 6.0554544523933395e-06;  // cbrt(2^-52)

}  // namespace

bool HasSquareJacobian(const Warp& warp) {
  return warp.dimension() == (IsVolume(warp.domain()) ? 3 : 2);
}

MapDensity DensityFromMap(const Warp& warp, const WarpParams& params, std::span<const double> u) {
  MapDensity out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!HasSquareJacobian(warp)) {
    out.density = nan;
    return out;
  }
  const int d = warp.dimension();
  if (auto columns = warp.derivatives(u, params)) {
    out.exact = true;
    out.density = 1 / JacobianDeterminant(warp.domain(), *columns);
    return out;
  }
  std::array<double, 4> at{};
  for (int i = 0; i < 4 && i < static_cast<int>(u.size()); ++i) at[i] = u[i];
  auto f = [&](int axis, double offset) {
    std::array<double, 4> v = at;
    v[axis] += offset;
    return warp.sample(std::span<const double>(v.data(), 4), params);
  };
  const Vec3 centre = warp.sample(std::span<const double>(at.data(), 4), params);
  // Columns at steps h and 2h: central inside, one-sided (second order) within 2h of 0 or 1
  std::array<Vec3, 3> fine{}, coarse{};
  for (int i = 0; i < d; ++i) {
    const double h = kStep;
    // Second differences at steps h and 2h: for a smooth map the coarse one is 4 times the fine
    // one (both h^2 f''); a jump or a kink in the stencil (a branch of the map, the fold-over's
    // diagonal) breaks that ratio
    Vec3 curve, coarse_curve;
    if (at[i] - 2 * h < 0) {
      Vec3 a = f(i, h), b = f(i, 2 * h), c = f(i, 4 * h);
      fine[i] = (-3.0 * centre + 4.0 * a - b) / (2 * h);
      coarse[i] = (-3.0 * centre + 4.0 * b - c) / (4 * h);
      curve = centre - 2.0 * a + b, coarse_curve = centre - 2.0 * b + c;
    } else if (at[i] + 2 * h >= 1) {
      Vec3 a = f(i, -h), b = f(i, -2 * h), c = f(i, -4 * h);
      fine[i] = (3.0 * centre - 4.0 * a + b) / (2 * h);
      coarse[i] = (3.0 * centre - 4.0 * b + c) / (4 * h);
      curve = centre - 2.0 * a + b, coarse_curve = centre - 2.0 * b + c;
    } else {
      Vec3 a = f(i, -h), b = f(i, h), c = f(i, -2 * h), e = f(i, 2 * h);
      fine[i] = (b - a) / (2 * h);
      coarse[i] = (e - c) / (4 * h);
      curve = a + b - 2.0 * centre, coarse_curve = c + e - 2.0 * centre;
    }
    // Curvature too small to matter against the slope (a linear map, or rounding) is smooth
    double slope = std::max(glm::length(fine[i]), 1e-300);
    if (glm::length(coarse_curve) <= 1e-6 * slope * h) continue;
    double ratio = glm::length(coarse_curve) / glm::length(curve);
    if (!(ratio >= 3 && ratio <= 5.5)) out.straddles = true;
  }
  const double fine_measure = JacobianDeterminant(warp.domain(), fine);
  const double coarse_measure = JacobianDeterminant(warp.domain(), coarse);
  out.density = 1 / fine_measure;
  // Both are second order: the error of the fine one is about a third of their difference
  out.error = std::abs(1 / fine_measure - 1 / coarse_measure) / 3;
  if (out.straddles || !std::isfinite(out.density)) out.density = nan;
  return out;
}

}  // namespace warpreel
