#pragma once
// Uniform and cosine-weighted hemispheres, and the uniform sphere (z up, phi = 2 pi u2).
//
// Conventions are chosen so consecutive stages move points as little as possible: every warp
// here takes phi = 2 pi u2 and lifts u1 into z, so uniform (z = u1) and cosine (z = sqrt(u1))
// agree at the horizon and at the pole, and a point only slides along its meridian.
#include <array>

#include "warps/warp.h"

namespace warpreel {

template <typename T>
Vec3T<T> SampleUniformHemisphere(Vec2T<T> u) {
  T z = u[0];
  T r = SafeSqrt(OneMinusSqr(z));
  T phi = 2 * Pi<T> * u[1];
  return {r * cos(phi), r * sin(phi), z};
}
inline double UniformHemispherePdf() { return 1 / (2 * Pi<double>); }
inline Vec2 InvertUniformHemisphereSample(const Vec3& w) {
  return {std::clamp(w.z, 0.0, OneMinusEpsilon<double>),
          std::min(SphericalPhi(w) / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

/// Malley's method on the polar disk: cos(theta) = sqrt(u1), phi = 2 pi u2. u1 = 0 would land on
/// the horizon, where the density is 0, so cos(theta) is kept at least sqrt(min normal).
template <typename T>
Vec3T<T> SampleCosineHemisphere(Vec2T<T> u) {
  T z2 = std::max(u[0], std::numeric_limits<T>::min());
  T z = sqrt(z2);
  T r = SafeSqrt(T(1) - z2);
  T phi = 2 * Pi<T> * u[1];
  return {r * cos(phi), r * sin(phi), z};
}
inline double CosineHemispherePdf(double cos_theta) { return std::max(cos_theta, 0.0) * InvPi<double>; }
inline Vec2 InvertCosineHemisphereSample(const Vec3& w) {
  return {std::clamp(w.z * w.z, 0.0, OneMinusEpsilon<double>),
          std::min(SphericalPhi(w) / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

template <typename T>
Vec3T<T> SampleUniformSphere(Vec2T<T> u) {
  // z = 1 - 2 u1 written so that both poles are exact
  T z = u[0] < T(0.5) ? T(1) - 2 * u[0] : -(2 * u[0] - T(1));
  T r = SafeSqrt(4 * u[0] * (T(1) - u[0]));  // sin(theta) = sqrt((1 - z)(1 + z))
  T phi = 2 * Pi<T> * u[1];
  return {r * cos(phi), r * sin(phi), z};
}
inline double UniformSpherePdf() { return 1 / (4 * Pi<double>); }
inline Vec2 InvertUniformSphereSample(const Vec3& w) {
  return {std::clamp((1 - w.z) / 2, 0.0, OneMinusEpsilon<double>),
          std::min(SphericalPhi(w) / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

struct UniformHemisphere {
  static constexpr std::string_view kName = "uniform_hemisphere";
  static constexpr std::string_view kDescription =
      "z = u1, phi = 2 pi u2; pdf 1/(2 pi) per steradian";
  static constexpr Domain kDomain = Domain::Hemisphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return SampleUniformHemisphere(Vec2T<T>(u[0], u[1]));
  }
  static double Pdf(const Vec3& w, const WarpParams&) { return w.z >= 0 ? UniformHemispherePdf() : 0.0; }
  static std::array<double, 4> Invert(const Vec3& w, const WarpParams&) {
    Vec2 u = InvertUniformHemisphereSample(w);
    return {u.x, u.y, 0, 0};
  }
};

struct CosineHemisphere {
  static constexpr std::string_view kName = "cosine_hemisphere";
  static constexpr std::string_view kDescription =
      "cos theta = sqrt(u1), phi = 2 pi u2 (Malley); pdf cos(theta)/pi per steradian";
  static constexpr Domain kDomain = Domain::Hemisphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return SampleCosineHemisphere(Vec2T<T>(u[0], u[1]));
  }
  static double Pdf(const Vec3& w, const WarpParams&) { return CosineHemispherePdf(w.z); }
  static std::array<double, 4> Invert(const Vec3& w, const WarpParams&) {
    Vec2 u = InvertCosineHemisphereSample(w);
    return {u.x, u.y, 0, 0};
  }
};

struct UniformSphere {
  static constexpr std::string_view kName = "uniform_sphere";
  static constexpr std::string_view kDescription =
      "z = 1 - 2 u1, phi = 2 pi u2; pdf 1/(4 pi) per steradian";
  static constexpr Domain kDomain = Domain::Sphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return SampleUniformSphere(Vec2T<T>(u[0], u[1]));
  }
  static double Pdf(const Vec3&, const WarpParams&) { return UniformSpherePdf(); }
  static std::array<double, 4> Invert(const Vec3& w, const WarpParams&) {
    Vec2 u = InvertUniformSphereSample(w);
    return {u.x, u.y, 0, 0};
  }
};

}  // namespace warpreel
