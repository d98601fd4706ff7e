#pragma once
// Forward-mode dual numbers: a value with its gradient along N seeds. A warp's Sample<T> run on
// Dual<N>, with u_i seeded by e_i, gives the map's Jacobian columns exactly (to rounding), with
// no step size to choose: the density the map really produces is 1 / |det J| (issue 18, item 3).
//
// The templated warps call the <cmath> functions unqualified (`sqrt(x)`, not `std::sqrt(x)`):
// the using-declarations below put the standard overloads into warpreel, so float, double and
// long double calls resolve to the very functions std:: names, and a Dual argument finds the
// overloads of this header. std::min, std::max and std::clamp need nothing: they compare with
// operator<, which compares values, so a branch picks the side it picks for double.
#include <array>
#include <cmath>
#include <compare>
#include <limits>

namespace warpreel {

using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cbrt;
using std::copysign;
using std::cos;
using std::exp;
using std::expm1;
using std::floor;
using std::hypot;
using std::log;
using std::log1p;
using std::nearbyint;
using std::pow;
using std::sin;
using std::sqrt;
using std::tan;

/// A value v and its derivatives d[i] = dv/ds_i along N seed directions.
template <int N>
struct Dual {
  double v = 0;
  std::array<double, N> d{};

  constexpr Dual() = default;
  /// A constant: all derivatives 0. Implicit, so that T(1), 2 * x and Pi<T> work for T = Dual.
  constexpr Dual(double value) : v(value) {}
  constexpr Dual(double value, const std::array<double, N>& grad) : v(value), d(grad) {}
  /// The seed variable s_i = value: derivative 1 along i, 0 along the others.
  static constexpr Dual Variable(double value, int i) {
    Dual x(value);
    x.d[i] = 1;
    return x;
  }

  constexpr Dual& operator+=(const Dual& b) { return *this = *this + b; }
  constexpr Dual& operator-=(const Dual& b) { return *this = *this - b; }
  constexpr Dual& operator*=(const Dual& b) { return *this = *this * b; }
  constexpr Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend constexpr Dual operator-(const Dual& a) {
    Dual r(-a.v);
    for (int i = 0; i < N; ++i) r.d[i] = -a.d[i];
    return r;
  }
  friend constexpr Dual operator+(const Dual& a) { return a; }
  friend constexpr Dual operator+(const Dual& a, const Dual& b) {
    Dual r(a.v + b.v);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] + b.d[i];
    return r;
  }
  friend constexpr Dual operator-(const Dual& a, const Dual& b) {
    Dual r(a.v - b.v);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] - b.d[i];
    return r;
  }
  friend constexpr Dual operator*(const Dual& a, const Dual& b) {
    Dual r(a.v * b.v);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
    return r;
  }
  friend constexpr Dual operator/(const Dual& a, const Dual& b) {
    Dual r(a.v / b.v);
    for (int i = 0; i < N; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) / b.v;
    return r;
  }
  // With a constant: fewer operations than promoting it to a Dual
  friend constexpr Dual operator*(const Dual& a, double b) {
    Dual r(a.v * b);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] * b;
    return r;
  }
  friend constexpr Dual operator*(double a, const Dual& b) { return b * a; }
  friend constexpr Dual operator/(const Dual& a, double b) {
    Dual r(a.v / b);
    for (int i = 0; i < N; ++i) r.d[i] = a.d[i] / b;
    return r;
  }

  // Comparisons read the value only, so control flow follows the double computation
  friend constexpr bool operator==(const Dual& a, const Dual& b) { return a.v == b.v; }
  friend constexpr std::partial_ordering operator<=>(const Dual& a, const Dual& b) {
    return a.v <=> b.v;
  }
};

/// The value without its derivatives (the identity for plain numbers): for an integer cast or a
/// call into code that is not templated.
inline constexpr double ValueOf(double x) {
  return x;
}
inline constexpr float ValueOf(float x) {
  return x;
}
inline constexpr long double ValueOf(long double x) {
  return x;
}
template <int N>
constexpr double ValueOf(const Dual<N>& x) {
  return x.v;
}

/// f(x) with f'(x) = df: the chain rule.
template <int N>
constexpr Dual<N> ChainRule(const Dual<N>& x, double f, double df) {
  Dual<N> r(f);
  for (int i = 0; i < N; ++i) r.d[i] = df * x.d[i];
  return r;
}

template <int N>
Dual<N> sqrt(const Dual<N>& x) {
  double s = std::sqrt(x.v);
  return ChainRule(x, s, 0.5 / s);
}
template <int N>
Dual<N> cbrt(const Dual<N>& x) {
  double c = std::cbrt(x.v);
  return ChainRule(x, c, 1 / (3 * c * c));
}
template <int N>
Dual<N> sin(const Dual<N>& x) {
  return ChainRule(x, std::sin(x.v), std::cos(x.v));
}
template <int N>
Dual<N> cos(const Dual<N>& x) {
  return ChainRule(x, std::cos(x.v), -std::sin(x.v));
}
template <int N>
Dual<N> tan(const Dual<N>& x) {
  double t = std::tan(x.v);
  return ChainRule(x, t, 1 + t * t);
}
template <int N>
Dual<N> asin(const Dual<N>& x) {
  return ChainRule(x, std::asin(x.v), 1 / std::sqrt((1 - x.v) * (1 + x.v)));
}
template <int N>
Dual<N> acos(const Dual<N>& x) {
  return ChainRule(x, std::acos(x.v), -1 / std::sqrt((1 - x.v) * (1 + x.v)));
}
template <int N>
Dual<N> atan(const Dual<N>& x) {
  return ChainRule(x, std::atan(x.v), 1 / (1 + x.v * x.v));
}
template <int N>
Dual<N> exp(const Dual<N>& x) {
  double e = std::exp(x.v);
  return ChainRule(x, e, e);
}
template <int N>
Dual<N> expm1(const Dual<N>& x) {
  return ChainRule(x, std::expm1(x.v), std::exp(x.v));
}
template <int N>
Dual<N> log(const Dual<N>& x) {
  return ChainRule(x, std::log(x.v), 1 / x.v);
}
/// d/dx log(1 + x) = 1 / (1 + x); 1 + x is exact where it matters (x near -1, by Sterbenz).
template <int N>
Dual<N> log1p(const Dual<N>& x) {
  return ChainRule(x, std::log1p(x.v), 1 / (1 + x.v));
}
template <int N>
Dual<N> pow(const Dual<N>& x, double p) {
  return ChainRule(x, std::pow(x.v, p), p * std::pow(x.v, p - 1));
}
template <int N>
Dual<N> abs(const Dual<N>& x) {
  return ChainRule(x, std::abs(x.v), std::signbit(x.v) ? -1.0 : 1.0);
}
template <int N>
Dual<N> fabs(const Dual<N>& x) {
  return abs(x);
}
/// Piecewise constant: derivative 0.
template <int N>
Dual<N> floor(const Dual<N>& x) {
  return Dual<N>(std::floor(x.v));
}
template <int N>
Dual<N> nearbyint(const Dual<N>& x) {
  return Dual<N>(std::nearbyint(x.v));
}
/// |x| with the sign of s: x's derivatives, negated where the sign flips.
template <int N>
Dual<N> copysign(const Dual<N>& x, const Dual<N>& s) {
  return ChainRule(x, std::copysign(x.v, s.v), std::signbit(x.v) == std::signbit(s.v) ? 1.0 : -1.0);
}
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  Dual<N> r(std::atan2(y.v, x.v));
  double r2 = x.v * x.v + y.v * y.v;
  for (int i = 0; i < N; ++i) r.d[i] = (x.v * y.d[i] - y.v * x.d[i]) / r2;
  return r;
}
template <int N>
Dual<N> hypot(const Dual<N>& x, const Dual<N>& y) {
  Dual<N> r(std::hypot(x.v, y.v));
  for (int i = 0; i < N; ++i) r.d[i] = (x.v * x.d[i] + y.v * y.d[i]) / r.v;
  return r;
}

}  // namespace warpreel

/// The limits of the value: numeric_limits<T>::min() and epsilon() in the warps' clamps.
template <int N>
struct std::numeric_limits<warpreel::Dual<N>> : std::numeric_limits<double> {
  static constexpr warpreel::Dual<N> min() noexcept { return numeric_limits<double>::min(); }
  static constexpr warpreel::Dual<N> max() noexcept { return numeric_limits<double>::max(); }
  static constexpr warpreel::Dual<N> lowest() noexcept { return numeric_limits<double>::lowest(); }
  static constexpr warpreel::Dual<N> epsilon() noexcept {
    return numeric_limits<double>::epsilon();
  }
  static constexpr warpreel::Dual<N> denorm_min() noexcept {
    return numeric_limits<double>::denorm_min();
  }
  static constexpr warpreel::Dual<N> infinity() noexcept {
    return numeric_limits<double>::infinity();
  }
  static constexpr warpreel::Dual<N> quiet_NaN() noexcept {
    return numeric_limits<double>::quiet_NaN();
  }
  /// Not an IEEE type: GLM's geometric functions refuse it, and vecmath.h's DotProduct,
  /// CrossProduct and Normalize write them out instead.
  static constexpr bool is_iec559 = false;
};
