#pragma once
// Vector types and the small numeric helpers every warp uses.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>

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
  return std::sqrt(std::max(x, T(0)));
}

/// asin/acos with the argument clamped into [-1, 1].
template <typename T>
inline T SafeAcos(T x) {
  return std::acos(std::clamp(x, T(-1), T(1)));
}
template <typename T>
inline T SafeAsin(T x) {
  return std::asin(std::clamp(x, T(-1), T(1)));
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
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), std::clamp(cos_theta, T(-1), T(1))};
}

/// phi of a direction in [0, 2pi).
template <typename T>
inline T SphericalPhi(const Vec3T<T>& w) {
  T p = std::atan2(w.y, w.x);
  return p < 0 ? p + 2 * Pi<T> : p;
}

/// An orthonormal frame around a unit z (Duff et al. 2017, "Building an orthonormal basis, revisited").
template <typename T>
struct Frame {
  Vec3T<T> x, y, z;
  static Frame FromZ(const Vec3T<T>& n) {
    T sign = std::copysign(T(1), n.z);
    T a = T(-1) / (sign + n.z);
    T b = n.x * n.y * a;
    return {Vec3T<T>(1 + sign * n.x * n.x * a, sign * b, -sign * n.x), Vec3T<T>(b, sign + n.y * n.y * a, -n.y), n};
  }
  Vec3T<T> ToWorld(const Vec3T<T>& v) const { return v.x * x + v.y * y + v.z * z; }
  Vec3T<T> ToLocal(const Vec3T<T>& v) const { return {glm::dot(v, x), glm::dot(v, y), glm::dot(v, z)}; }
};

}  // namespace warpreel
