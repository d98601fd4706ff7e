#pragma once
// The identity warps: the uniforms themselves, drawn as the unit square or cube.
#include <array>

#include "warps/warp.h"

namespace warpreel {

struct Square {
  static constexpr std::string_view kName = "square";
  static constexpr std::string_view kDescription = "identity: (u1, u2) in [0,1)^2, pdf 1 per area";
  static constexpr Domain kDomain = Domain::Square;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return {u[0], u[1], T(0)};
  }
  static double Pdf(const Vec3& x, const WarpParams&) {
    return x.x >= 0 && x.x < 1 && x.y >= 0 && x.y < 1 ? 1.0 : 0.0;
  }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) { return {x.x, x.y, 0, 0}; }
};

struct Cube {
  static constexpr std::string_view kName = "cube";
  static constexpr std::string_view kDescription = "identity: (u1, u2, u3) in [0,1)^3, pdf 1 per volume";
  static constexpr Domain kDomain = Domain::Cube;
  static constexpr int kDimension = 3;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return {u[0], u[1], u[2]};
  }
  static double Pdf(const Vec3& x, const WarpParams&) {
    auto in = [](double v) { return v >= 0 && v < 1; };
    return in(x.x) && in(x.y) && in(x.z) ? 1.0 : 0.0;
  }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) { return {x.x, x.y, x.z, 0}; }
};

}  // namespace warpreel
