#pragma once
// Uniform sampling of the unit disk: the polar map and Shirley-Chiu's concentric map.
#include <array>

#include "warps/warp.h"

namespace warpreel {

/// Polar map: r = sqrt(u1), phi = 2 pi u2. Simple, but squashes cells near the centre.
template <typename T>
Vec2T<T> SampleUniformDiskPolar(Vec2T<T> u) {
  T r = sqrt(u[0]);
  T phi = 2 * Pi<T> * u[1];
  return {r * cos(phi), r * sin(phi)};
}

inline Vec2 InvertUniformDiskPolarSample(Vec2 p) {
  double phi = std::atan2(p.y, p.x);
  if (phi < 0) phi += 2 * Pi<double>;
  return {std::min(p.x * p.x + p.y * p.y, OneMinusEpsilon<double>),
          std::min(phi / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

/// Shirley and Chiu 1997: maps concentric squares to concentric circles, keeping cells compact.
template <typename T>
Vec2T<T> SampleUniformDiskConcentric(Vec2T<T> u) {
  // Map u to [-1,1]^2 and handle the origin
  Vec2T<T> o(2 * u[0] - 1, 2 * u[1] - 1);
  if (o.x == 0 && o.y == 0) return {0, 0};
  // Apply the concentric mapping: the larger coordinate is the radius
  T r, theta;
  if (abs(o.x) > abs(o.y)) {
    r = o.x;
    theta = Pi<T> / 4 * (o.y / o.x);
  } else {
    r = o.y;
    theta = Pi<T> / 2 - Pi<T> / 4 * (o.x / o.y);
  }
  return {r * cos(theta), r * sin(theta)};
}

inline Vec2 InvertUniformDiskConcentricSample(Vec2 p) {
  double theta = std::atan2(p.y, p.x);  // in [-pi, pi]
  double r = std::sqrt(p.x * p.x + p.y * p.y);
  if (theta < -Pi<double> / 4) theta += 2 * Pi<double>;  // into [-pi/4, 7pi/4)
  double a, b;
  if (theta < Pi<double> / 4) {  // right wedge: r = a
    a = r;
    b = theta * 4 / Pi<double> * r;
  } else if (theta < 3 * Pi<double> / 4) {  // top wedge: r = b
    b = r;
    a = -(theta - Pi<double> / 2) * 4 / Pi<double> * r;
  } else if (theta < 5 * Pi<double> / 4) {  // left wedge: r = -a
    a = -r;
    b = (theta - Pi<double>) * 4 / Pi<double> * a;
  } else {  // bottom wedge: r = -b
    b = -r;
    a = -(theta - 3 * Pi<double> / 2) * 4 / Pi<double> * b;
  }
  auto to_unit = [](double v) { return std::clamp((v + 1) / 2, 0.0, OneMinusEpsilon<double>); };
  return {to_unit(a), to_unit(b)};
}

/// Points within float rounding of the rim count as inside: a float sample at u1 = 1- can land
/// at |p|^2 = 1 + 1e-7.
inline double UniformDiskPdf(Vec2 p) {
  return p.x * p.x + p.y * p.y <= 1 + 1e-6 ? InvPi<double> : 0.0;
}

struct UniformDiskPolar {
  static constexpr std::string_view kName = "uniform_disk_polar";
  static constexpr std::string_view kDescription = "r = sqrt(u1), phi = 2 pi u2; pdf 1/pi per area";
  static constexpr Domain kDomain = Domain::Disk;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return Vec3T<T>(SampleUniformDiskPolar(Vec2T<T>(u[0], u[1])), T(0));
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return UniformDiskPdf(Vec2(x)); }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) {
    Vec2 u = InvertUniformDiskPolarSample(Vec2(x));
    return {u.x, u.y, 0, 0};
  }
};

struct UniformDiskConcentric {
  static constexpr std::string_view kName = "uniform_disk_concentric";
  static constexpr std::string_view kDescription =
      "Shirley-Chiu concentric map of [-1,1]^2 onto the disk; pdf 1/pi per area";
  static constexpr Domain kDomain = Domain::Disk;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return Vec3T<T>(SampleUniformDiskConcentric(Vec2T<T>(u[0], u[1])), T(0));
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return UniformDiskPdf(Vec2(x)); }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) {
    Vec2 u = InvertUniformDiskConcentricSample(Vec2(x));
    return {u.x, u.y, 0, 0};
  }
};

}  // namespace warpreel
