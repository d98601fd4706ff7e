#pragma once
// The standard normal CDF and its inverse (the quantile, or probit), accurate over all of (0, 1).
//
// pbrt-v4 and most renderers write the quantile as sqrt(2) erfinv(2u - 1): 2u - 1 keeps only the
// absolute precision of 1, so the tail loses digits as u -> 0 and collapses where 2u - 1 rounds to
// -1 (u < 2^-25 in float). Wichura's AS241 works on min(u, 1 - u) itself, so it keeps full
// relative precision down to the smallest positive double.

#include "math/dual.h"

namespace warpreel {

/// Phi^-1(u), Wichura 1988, AS241 PPND16: relative error at most 8e-16 over all of (0, 1) (a
/// sweep against Boost.Math's long double quantile; 4e-16 against a 50-digit table, see
/// tests/test_warps.cpp). u = 0 and u = 1 are clamped to the nearest representable tail
/// probability 4.9e-324, so the result is finite: InverseNormalCdf(0) = -38.4674,
/// InverseNormalCdf(1) = +38.4674; NaN stays NaN.
double InverseNormalCdf(double u);

/// Phi^-1(u), AS241 PPND7: the same three regions with degree-3/2 rational functions instead of
/// 7/7, for float precision: 1.6x as fast as PPND16 on uniform u (20 vs 33 ns a call, -O3).
/// Measured relative error 1.2e-7 in double and 3.5e-7 for the float overload, which computes in
/// float; the tests bound them by 1.5e-7 and 5e-7. Clamped at 0 and 1 to the smallest positive
/// value of the type (float: -14.12).
double InverseNormalCdfFast(double u);
float InverseNormalCdfFast(float u);

/// d/du of InverseNormalCdf and InverseNormalCdfFast in double: the derivative of the rational
/// functions as computed (AS241 run on a dual number), so that a warp's Jacobian is that of the
/// map it samples. For PPND16 it equals 1 / phi(Phi^-1(u)) to about 1e-15; for PPND7 it differs
/// from that by the approximation's own error, about 1e-6. 0 where u is clamped (0 and 1).
double InverseNormalCdfDerivative(double u);
double InverseNormalCdfFastDerivative(double u);

/// The quantiles of a dual number: the derivatives by the chain rule.
template <int N>
Dual<N> InverseNormalCdf(const Dual<N>& u) {
  return ChainRule(u, InverseNormalCdf(u.v), InverseNormalCdfDerivative(u.v));
}
template <int N>
Dual<N> InverseNormalCdfFast(const Dual<N>& u) {
  return ChainRule(u, InverseNormalCdfFast(u.v), InverseNormalCdfFastDerivative(u.v));
}

/// Phi(x) = erfc(-x / sqrt 2) / 2, with full relative precision in the lower tail.
double NormalCdf(double x);

/// The standard normal density exp(-x^2/2) / sqrt(2 pi).
double NormalPdf(double x);

}  // namespace warpreel
