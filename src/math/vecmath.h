#pragma once
// Vector types and the small numeric helpers every warp uses.
#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <glm/glm.hpp>

#include "math/dual.h"

namespace warpreel {

template <typename T>
using Vec2T = glm::vec<2, T, glm::defaultp>;
template <typename T>
using Vec3T = glm::vec<3, T, glm::defaultp>;
using Vec2 = Vec2T<double>;
using Vec3 = Vec3T<double>;
using Vec2f = Vec2T<float>;
using Vec3f = Vec3T<float>;

template <typename T>
inline constexpr T Pi = T(3.14159265358979323846264338327950288);
template <typename T>
inline constexpr T InvPi = T(0.318309886183790671537767526745028724);

/// The largest value below 1 of type T (the top of a uniform in [0, 1)).
template <typename T>
inline constexpr T OneMinusEpsilon = T(1) - std::numeric_limits<T>::epsilon() / T(2);

/// sqrt that treats tiny negative round-off as zero instead of returning NaN.
template <typename T>
inline T SafeSqrt(T x) {
  return sqrt(std::max(x, T(0)));
}

/// asin/acos with the argument clamped into [-1, 1].
template <typename T>
inline T SafeAcos(T x) {
  return acos(std::clamp(x, T(-1), T(1)));
}
template <typename T>
inline T SafeAsin(T x) {
  return asin(std::clamp(x, T(-1), T(1)));
}

template <typename T>
inline T Sqr(T x) {
  return x * x;
}

/// 1 - x^2 computed as (1 - x)(1 + x), exact near |x| = 1.
template <typename T>
inline T OneMinusSqr(T x) {
  return (T(1) - x) * (T(1) + x);
}

/// Spherical direction from sin/cos of theta and phi (z up).
template <typename T>
inline Vec3T<T> SphericalDirection(T sin_theta, T cos_theta, T phi) {
  sin_theta = std::clamp(sin_theta, T(-1), T(1));
  return {sin_theta * cos(phi), sin_theta * sin(phi), std::clamp(cos_theta, T(-1), T(1))};
}

/// phi of a direction in [0, 2pi).
template <typename T>
inline T SphericalPhi(const Vec3T<T>& w) {
  T p = atan2(w.y, w.x);
  return p < 0 ? p + 2 * Pi<T> : p;
}

/// glm::dot, glm::cross and glm::normalize, which accept only IEEE types; for Dual they are
/// written out. float and double keep GLM's own, so their results do not change by a bit.
template <typename T>
inline T DotProduct(const Vec3T<T>& a, const Vec3T<T>& b) {
  if constexpr (std::is_floating_point_v<T>)
    return glm::dot(a, b);
  else
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename T>
inline Vec3T<T> CrossProduct(const Vec3T<T>& a, const Vec3T<T>& b) {
  if constexpr (std::is_floating_point_v<T>)
    return glm::cross(a, b);
  else
    return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}
template <typename T>
inline Vec3T<T> Normalize(const Vec3T<T>& v) {
  if constexpr (std::is_floating_point_v<T>)
    return glm::normalize(v);
  else
    return v * (T(1) / sqrt(DotProduct(v, v)));
}

/// An orthonormal frame around a unit z (Duff et al. 2017, "Building an orthonormal basis, revisited").
template <typename T>
struct Frame {
  Vec3T<T> x, y, z;
  static Frame FromZ(const Vec3T<T>& n) {
    T sign = copysign(T(1), n.z);
    T a = T(-1) / (sign + n.z);
    T b = n.x * n.y * a;
    return {Vec3T<T>(1 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3T<T>(b, sign + n.y * n.y * a, -n.y), n};
  }
  Vec3T<T> ToWorld(const Vec3T<T>& v) const { return v.x * x + v.y * y + v.z * z; }
  Vec3T<T> ToLocal(const Vec3T<T>& v) const {
    return {DotProduct(v, x), DotProduct(v, y), DotProduct(v, z)};
  }
};

}  // namespace warpreel
