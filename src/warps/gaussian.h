#pragma once
// The seed's Gaussian path: exponential -> Rayleigh -> Box-Muller -> 3D Gaussians, and the 3D
// Gaussian by the per-axis inverse CDF that the seed's future work asks for (it keeps locality).
//
// Conventions keep the stages in correspondence: u1 is the abscissa of the strips and the angle
// phi = 2 pi u1 of Box-Muller, u2 drives the exponential variate E = -log(1 - u2) / rate, the
// Rayleigh radius sqrt(2E) and the Box-Muller radius. -log(1 - u) is computed as -log1p(-u).
#include <array>

#include "warps/normal_cdf.h"
#include "warps/warp.h"

namespace warpreel {

/// Exponential variate of rate lambda by inversion: -log(1 - u) / lambda (seed, "Via inverse CDF").
template <typename T>
T SampleExponential(T u, T rate) {
  return -log1p(-std::min(u, OneMinusEpsilon<T>)) / rate;
}
inline double ExponentialPdf(double x, double rate) {
  return x >= 0 ? rate * std::exp(-rate * x) : 0.0;
}
inline double InvertExponentialSample(double x, double rate) {
  return std::clamp(-std::expm1(-rate * x), 0.0, OneMinusEpsilon<double>);
}

/// Rayleigh radius sqrt(2E), E exponential of rate lambda. u = 0 would give r = 0, where the
/// density is 0, so u is kept at least the smallest normal number (r >= 2e-154 in double).
template <typename T>
T SampleRayleigh(T u, T rate) {
  u = std::clamp(u, std::numeric_limits<T>::min(), OneMinusEpsilon<T>);
  return sqrt(-2 * log1p(-u)) / sqrt(rate);
}
inline double RayleighPdf(double r, double rate) {
  return r >= 0 ? rate * r * std::exp(-rate * r * r / 2) : 0.0;
}
inline double InvertRayleighSample(double r, double rate) {
  return std::clamp(-std::expm1(-rate * r * r / 2), 0.0, OneMinusEpsilon<double>);
}

/// Box-Muller (seed, Devroye 1986 5.4.4): phi = 2 pi u1 uniform on the circle, radius Rayleigh(u2).
template <typename T>
Vec2T<T> SampleBoxMuller(Vec2T<T> u) {
  T r = SampleRayleigh(u[1], T(1));
  T phi = 2 * Pi<T> * u[0];
  return {r * cos(phi), r * sin(phi)};
}
inline double BoxMullerPdf(Vec2 p) {
  return std::exp(-(p.x * p.x + p.y * p.y) / 2) / (2 * Pi<double>);
}
inline Vec2 InvertBoxMullerSample(Vec2 p) {
  double phi = std::atan2(p.y, p.x);
  if (phi < 0) phi += 2 * Pi<double>;
  return {std::min(phi / (2 * Pi<double>), OneMinusEpsilon<double>),
          InvertRayleighSample(std::hypot(p.x, p.y), 1.0)};
}

/// The standard normal density in R^3, per volume.
inline double StandardNormal3Pdf(const Vec3& x) {
  return std::exp(-glm::dot(x, x) / 2) / std::pow(2 * Pi<double>, 1.5);
}

/// Floor on u for the per-axis inverse CDF: u = 0 maps to Phi^-1(2^-126) = -12.95 in float and in
/// double alike (not to -38.5, the double limit), so float and double stages agree there and the
/// density at the sample stays representable (3.6e-111) even with all three axes at the floor.
/// The floor moves only u < 1.2e-38, a probability no generator produces.
template <typename T>
T ClampNormalUniform(T u) {
  return std::max(u, T(std::numeric_limits<float>::min()));
}

inline constexpr std::array<ParamSpec, 1> kRateParams{{{"rate",
                                                        false,
                                                        1e-6,
                                                        1e6,
                                                        false,
                                                        false,
                                                        "rate lambda of the exponential variate",
                                                        {1.0},
                                                        0.05,
                                                        20,
                                                        true}}};
inline constexpr int kRateSlot = ScalarSlot(kRateParams, "rate");

/// The rates `warpreel check` tests besides the default.
inline std::vector<WarpParams> RateVariants(const WarpParams& defaults) {
  std::vector<WarpParams> out;
  for (double rate : {0.5, 2.0}) {
    out.push_back(defaults);
    out.back().scalar(kRateSlot) = rate;
  }
  return out;
}

struct Exponential {
  static constexpr std::string_view kName = "exponential";
  static constexpr std::string_view kDescription =
      "(u1, -log1p(-u2)/rate); pdf rate exp(-rate y) per area on [0,1) x [0,inf)";
  static constexpr Domain kDomain = Domain::Strip;
  static constexpr int kDimension = 2;
  static constexpr auto kParams = kRateParams;
  static std::vector<WarpParams> CheckVariants(const WarpParams& d) { return RateVariants(d); }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return {u[0], SampleExponential(u[1], T(params.scalar(kRateSlot))), T(0)};
  }
  static double Pdf(const Vec3& x, const WarpParams& params) {
    return x.x >= 0 && x.x < 1 ? ExponentialPdf(x.y, params.scalar(kRateSlot)) : 0.0;
  }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams& params) {
    return {x.x, InvertExponentialSample(x.y, params.scalar(kRateSlot)), 0, 0};
  }
};

struct Rayleigh {
  static constexpr std::string_view kName = "rayleigh";
  static constexpr std::string_view kDescription =
      "(u1, sqrt(-2 log1p(-u2)/rate)); pdf rate y exp(-rate y^2/2) per area on [0,1) x [0,inf)";
  static constexpr Domain kDomain = Domain::Strip;
  static constexpr int kDimension = 2;
  static constexpr auto kParams = kRateParams;
  static std::vector<WarpParams> CheckVariants(const WarpParams& d) { return RateVariants(d); }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return {u[0], SampleRayleigh(u[1], T(params.scalar(kRateSlot))), T(0)};
  }
  static double Pdf(const Vec3& x, const WarpParams& params) {
    return x.x >= 0 && x.x < 1 ? RayleighPdf(x.y, params.scalar(kRateSlot)) : 0.0;
  }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams& params) {
    return {x.x, InvertRayleighSample(x.y, params.scalar(kRateSlot)), 0, 0};
  }
};

struct BoxMuller {
  static constexpr std::string_view kName = "box_muller";
  static constexpr std::string_view kDescription =
      "r = sqrt(-2 log1p(-u2)), phi = 2 pi u1; pdf exp(-|x|^2/2)/(2 pi) per area";
  static constexpr Domain kDomain = Domain::Plane;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return Vec3T<T>(SampleBoxMuller(Vec2T<T>(u[0], u[1])), T(0));
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return BoxMullerPdf(Vec2(x)); }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) {
    Vec2 u = InvertBoxMullerSample(Vec2(x));
    return {u.x, u.y, 0, 0};
  }
};

/// The seed's 3D Gaussian: two Box-Muller pairs from (u1, u2) and (u3, u4), three of the four
/// components kept. Not invertible: the fourth component is dropped.
struct GaussianBoxMuller3D {
  static constexpr std::string_view kName = "gaussian_box_muller_3d";
  static constexpr std::string_view kDescription =
      "(BoxMuller(u1,u2), BoxMuller(u3,u4).x); pdf exp(-|x|^2/2)/(2 pi)^(3/2) per volume";
  static constexpr Domain kDomain = Domain::Space;
  static constexpr int kDimension = 4;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    Vec2T<T> a = SampleBoxMuller(Vec2T<T>(u[0], u[1]));
    Vec2T<T> b = SampleBoxMuller(Vec2T<T>(u[2], u[3]));
    return {a.x, a.y, b.x};
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return StandardNormal3Pdf(x); }
};

/// Per-axis inversion x_i = Phi^-1(u_i): nearby u stay nearby, so animations keep locality.
struct GaussianInverseCdf3D {
  static constexpr std::string_view kName = "gaussian_inverse_cdf_3d";
  static constexpr std::string_view kDescription =
      "x_i = Phi^-1(u_i) by AS241 PPND16 (1e-16); pdf exp(-|x|^2/2)/(2 pi)^(3/2) per volume";
  static constexpr Domain kDomain = Domain::Space;
  static constexpr int kDimension = 3;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    // Computed in double for every T; a Dual takes normal_cdf.h's overload with the derivative
    auto axis = [](T v) { return T(InverseNormalCdf(ClampNormalUniform(v))); };
    return {axis(u[0]), axis(u[1]), axis(u[2])};
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return StandardNormal3Pdf(x); }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams&) {
    auto axis = [](double v) { return std::min(NormalCdf(v), OneMinusEpsilon<double>); };
    return {axis(x.x), axis(x.y), axis(x.z), 0};
  }
};

/// The same map with AS241 PPND7 (relative error ~1e-7, float precision), computed in T.
struct GaussianInverseCdf3DFast {
  static constexpr std::string_view kName = "gaussian_inverse_cdf_3d_fast";
  static constexpr std::string_view kDescription =
      "x_i = Phi^-1(u_i) by AS241 PPND7 (1e-7); pdf exp(-|x|^2/2)/(2 pi)^(3/2) per volume";
  static constexpr Domain kDomain = Domain::Space;
  static constexpr int kDimension = 3;
  /// PPND7 approximates the quantile to 1e-7 relative, its slope to about 1e-5 in the tails: the
  /// density its map really samples is the Gaussian's within that, not exactly.
  static constexpr double kDensityTolerance = 1e-4;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    auto axis = [](T v) { return InverseNormalCdfFast(ClampNormalUniform(v)); };
    return {axis(u[0]), axis(u[1]), axis(u[2])};
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return StandardNormal3Pdf(x); }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams& params) {
    return GaussianInverseCdf3D::Invert(x, params);
  }
};

}  // namespace warpreel
