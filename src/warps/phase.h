#pragma once
// The seed's future work: Henyey-Greenstein and von Mises-Fisher (the spherical Gaussian) lobes
// around +z. Both take phi = 2 pi u2 and send u1 = 0 to the pole +z, as uniform_sphere does, and
// both reduce to uniform_sphere point for point as g -> 0 and kappa -> 0.
#include <array>

#include "warps/warp.h"

namespace warpreel {

/// (1 - cos(theta), 1 + cos(theta)) of w, each from the horizontal components where it is small:
/// a float sample near a pole stores x and y with full relative precision, but z only to 6e-8.
inline Vec2 OneMinusPlusCosTheta(const Vec3& w) {
  double len = glm::length(w), xy2 = w.x * w.x + w.y * w.y;
  double far = (len + std::abs(w.z)) / len, near = xy2 / (len * (len + std::abs(w.z)));
  return w.z > 0 ? Vec2(near, far) : Vec2(far, near);
}

/// Henyey-Greenstein with g > 0 scattering forward, around +z (light arrives travelling along
/// +z): p(w) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos(theta))^(3/2)) per steradian, theta from +z.
/// This is pbrt-v4's (1 + g^2 + 2 g cos) with cos = wo . wi, where wo = -z points back.
/// Inverse CDF in v = u1 (the mass beyond theta), solved for 1 -+ cos(theta) so that nothing
/// cancels, even for g -> 0 where the textbook form divides by g:
///   t = 1 + g - 2 g v,  1 - cos = 2 (1-g)^2 v (1 + g - g v) / t^2,
///   1 + cos = 2 (1+g)^2 (1-v)(1 - g v) / t^2,  sin = 2 (1-g^2) sqrt(v (1-v)(1+g-gv)(1-gv)) / t^2.
template <typename T>
Vec3T<T> SampleHenyeyGreenstein(Vec2T<T> u, T g) {
  g = std::clamp(g, -OneMinusEpsilon<T>, OneMinusEpsilon<T>);  // g = +-1 after a float cast
  // t = 1 + g - 2 g v, 1 + g - g v and 1 - g v, each as a sum of non-negative terms
  T v = u[0], w = 1 - v;
  T t = g >= 0 ? (1 - g) + 2 * g * w : (1 + g) - 2 * g * v;
  T a = g >= 0 ? 1 + g * w : (1 + g) - g * v;
  T b = g >= 0 ? (1 - g) + g * w : 1 - g * v;
  T one_minus_cos = 2 * Sqr(1 - g) * v * a / (t * t);
  T one_plus_cos = 2 * Sqr(1 + g) * w * b / (t * t);
  T sin_theta = 2 * ((1 - g) * (1 + g)) * sqrt(v * w * a * b) / (t * t);
  return SphericalDirection(sin_theta, (one_plus_cos - one_minus_cos) / 2, 2 * Pi<T> * u[1]);
}
/// 1 + g^2 - 2 g cos as (1 - g)^2 + 2 g (1 - cos) or (1 + g)^2 - 2 g (1 + cos): no cancellation.
inline double HenyeyGreensteinDenominator(const Vec3& w, double g) {
  Vec2 c = OneMinusPlusCosTheta(w);
  return g >= 0 ? Sqr(1 - g) + 2 * g * c.x : Sqr(1 + g) - 2 * g * c.y;
}
inline double HenyeyGreensteinPdf(const Vec3& w, double g) {
  double denom = HenyeyGreensteinDenominator(w, g);
  return (1 - g * g) / (4 * Pi<double> * denom * std::sqrt(denom));
}
/// v = (1 + g)(1 - cos) / ((D + 1 - g) D), D = sqrt(1 + g^2 - 2 g cos): the CDF, rearranged.
inline Vec2 InvertHenyeyGreensteinSample(const Vec3& w, double g) {
  double d = std::sqrt(HenyeyGreensteinDenominator(w, g));
  double v = (1 + g) * OneMinusPlusCosTheta(w).x / ((d + 1 - g) * d);
  return {std::clamp(v, 0.0, OneMinusEpsilon<double>),
          std::min(SphericalPhi(w) / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

/// von Mises-Fisher on S^2 around +z, Jakob 2012, "Numerically stable sampling of the von Mises
/// Fisher distribution on S^2": 1 - cos(theta) = -log1p(u1 expm1(-2 kappa)) / kappa, which is
/// exact for kappa -> 0 and cannot overflow for large kappa (kappa = 1e4: expm1 = -1).
template <typename T>
Vec3T<T> SampleVonMisesFisher(Vec2T<T> u, T kappa) {
  T one_minus_cos = kappa > 0 ? -log1p(u[0] * expm1(-2 * kappa)) / kappa : 2 * u[0];
  one_minus_cos = std::clamp(one_minus_cos, T(0), T(2));
  T sin_theta = sqrt(one_minus_cos * (2 - one_minus_cos));
  return SphericalDirection(sin_theta, 1 - one_minus_cos, 2 * Pi<T> * u[1]);
}
/// kappa / (2 pi (1 - e^(-2 kappa))) e^(kappa (cos - 1)) per steradian; 1/(4 pi) at kappa = 0.
inline double VonMisesFisherPdf(const Vec3& w, double kappa) {
  if (kappa == 0) return 1 / (4 * Pi<double>);
  return kappa / (-2 * Pi<double> * std::expm1(-2 * kappa)) *
         std::exp(-kappa * OneMinusPlusCosTheta(w).x);
}
inline Vec2 InvertVonMisesFisherSample(const Vec3& w, double kappa) {
  double one_minus_cos = OneMinusPlusCosTheta(w).x;
  double v =
      kappa > 0 ? std::expm1(-kappa * one_minus_cos) / std::expm1(-2 * kappa) : one_minus_cos / 2;
  return {std::clamp(v, 0.0, OneMinusEpsilon<double>),
          std::min(SphericalPhi(w) / (2 * Pi<double>), OneMinusEpsilon<double>)};
}

struct HenyeyGreenstein {
  static constexpr std::string_view kName = "henyey_greenstein";
  static constexpr std::string_view kDescription =
      "Henyey-Greenstein, forward (+z) for g > 0; pdf (1-g^2)/(4pi (1+g^2-2g cos)^1.5) per "
      "steradian";
  static constexpr Domain kDomain = Domain::Sphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 1> kParams{
      {{"g", false, -1, 1, true, true, "asymmetry: mean cosine, > 0 forward", {0.0}, -0.99, 0.99}}};
  static constexpr int kG = ScalarSlot(kParams, "g");
  static std::vector<WarpParams> CheckVariants(const WarpParams& defaults) {
    std::vector<WarpParams> out;
    for (double g : {-0.9, 0.0, 0.3, 0.9}) out.push_back(defaults), out.back().scalar(kG) = g;
    return out;
  }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return SampleHenyeyGreenstein(Vec2T<T>(u[0], u[1]), T(params.scalar(kG)));
  }
  static double Pdf(const Vec3& w, const WarpParams& params) {
    return HenyeyGreensteinPdf(w, params.scalar(kG));
  }
  static std::array<double, 4> Invert(const Vec3& w, const WarpParams& params) {
    Vec2 u = InvertHenyeyGreensteinSample(w, params.scalar(kG));
    return {u.x, u.y, 0, 0};
  }
};

struct VonMisesFisher {
  static constexpr std::string_view kName = "von_mises_fisher";
  static constexpr std::string_view kDescription =
      "1 - cos = -log1p(u1 expm1(-2k))/k (Jakob 2012); pdf k e^(k(cos-1))/(2pi(1-e^-2k)) per "
      "steradian";
  static constexpr Domain kDomain = Domain::Sphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 1> kParams{{{"kappa",
                                                      false,
                                                      0,
                                                      1e6,
                                                      false,
                                                      false,
                                                      "concentration, 0 = uniform",
                                                      {5.0},
                                                      0.1,
                                                      1000,
                                                      true}}};
  static constexpr int kKappa = ScalarSlot(kParams, "kappa");
  static std::vector<WarpParams> CheckVariants(const WarpParams& defaults) {
    std::vector<WarpParams> out;
    for (double k : {0.0, 1.0, 10.0, 100.0}) out.push_back(defaults), out.back().scalar(kKappa) = k;
    return out;
  }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return SampleVonMisesFisher(Vec2T<T>(u[0], u[1]), T(params.scalar(kKappa)));
  }
  static double Pdf(const Vec3& w, const WarpParams& params) {
    return VonMisesFisherPdf(w, params.scalar(kKappa));
  }
  static std::array<double, 4> Invert(const Vec3& w, const WarpParams& params) {
    Vec2 u = InvertVonMisesFisherSample(w, params.scalar(kKappa));
    return {u.x, u.y, 0, 0};
  }
};

}  // namespace warpreel
