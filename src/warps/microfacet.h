#pragma once
// Anisotropic Trowbridge-Reitz (GGX) microfacet normals: the NDF lobe D(wm) cos(theta_m) (seed,
// pbrt-v4 eq. 9.16) and the visible normals of a view direction wi (Heitz 2018).
#include <array>
#include <string>

#include <fmt/format.h>

#include "warps/warp.h"

namespace warpreel {

/// (sin, cos) of 2 pi u, exact at the quarter turns u = k/4: the argument is reduced to the
/// nearest quarter first (u - k/4 is exact), so cos(2 pi 0.25) is 0, not 6e-17 (float: -4e-8).
template <typename T>
Vec2T<T> SinCos2Pi(T u) {
  T k = nearbyint(4 * u), f = u - k / 4;
  T s = sin(2 * Pi<T> * f), c = cos(2 * Pi<T> * f);
  switch (int(ValueOf(k)) & 3) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

/// Trowbridge-Reitz with roughness alpha_x, alpha_y; sampling in T, densities in double.
template <typename T>
struct TrowbridgeReitz {
  T alpha_x, alpha_y;

  /// The NDF sample's azimuth, branch-free: tan(phi) = (ay / ax) tan(2 pi u) in the quadrant of
  /// 2 pi u. The seed's atan(tan) plus a quadrant offset depends on the sign tan(2 pi u) rounds
  /// to at the quarter turns: u = 0.75 lands at 5 pi/2 = pi/2 in double, u = 0.25 at -pi/2 in
  /// float, instead of 3 pi/2 and pi/2.
  T SamplePhi(T u) const {
    Vec2T<T> sc = SinCos2Pi(u);
    T phi = atan2(alpha_y * sc.x, alpha_x * sc.y);
    return phi < 0 ? phi + 2 * Pi<T> : phi;
  }

  /// wm with density D(wm) cos(theta_m) per steradian (Walter et al. 2007, anisotropic form).
  Vec3T<T> SampleWm(Vec2T<T> u) const { return SampleWmAt(SinCos2Pi(u[0]), u[1]); }

  /// SampleWm(u) given sc = SinCos2Pi(u1) (a caller that samples the same u1 again keeps it).
  Vec3T<T> SampleWmAt(Vec2T<T> sc, T u_2) const {
    // (cos, sin) of SamplePhi(u1): the direction of (ax cos 2 pi u1, ay sin 2 pi u1)
    T len = hypot(alpha_x * sc.y, alpha_y * sc.x);
    T cos_phi = alpha_x * sc.y / len, sin_phi = alpha_y * sc.x / len;
    // tan^2(theta) = u2 / ((1 - u2)(cos^2 phi / ax^2 + sin^2 phi / ay^2)), the seed's theta_m
    T u2 = std::min(u_2, OneMinusEpsilon<T>);
    T tan2_theta = u2 / ((1 - u2) * (Sqr(cos_phi / alpha_x) + Sqr(sin_phi / alpha_y)));
    // cos and sin from tan^2: sqrt(1 - cos^2) loses the whole lobe in float at alpha = 1e-4
    T cos_theta = 1 / sqrt(1 + tan2_theta);
    T sin_theta = sqrt(tan2_theta) * cos_theta;
    return {sin_theta * cos_phi, sin_theta * sin_phi, cos_theta};
  }

  /// wm with density D_wi(wm) per steradian: Heitz 2018, "Sampling the GGX Distribution of
  /// Visible Normals" (JCGT 7(4)), with phi = 2 pi u1 and r = sqrt(u2) so that wi = +z gives
  /// exactly SampleWm. Dupuy and Benyoub 2023's cap map sends the whole rim wm . wi = 0 to the
  /// single point -wi, where wm loses all precision; the disk map here does not, and each of
  /// its cancellations near the rim is rewritten below as a product of non-negative factors.
  Vec3T<T> SampleVisibleWm(Vec3T<T> wi, Vec2T<T> u) const {
    // Stretch wi into the hemisphere configuration (alpha = 1) and build a frame around it
    Vec3T<T> wh = Normalize(Vec3T<T>(alpha_x * wi.x, alpha_y * wi.y, wi.z));
    T rho = hypot(wh.x, wh.y);
    Vec3T<T> t1 = rho > 0 ? Vec3T<T>(-wh.y / rho, wh.x / rho, 0) : Vec3T<T>(1, 0, 0);
    Vec3T<T> t2 = CrossProduct(wh, t1);
    // Uniform point (d1, d2) = r (cos, sin)(2 pi u1) on the unit disk
    T u2 = std::min(u[1], OneMinusEpsilon<T>), one_minus_r2 = 1 - u2;
    T r = sqrt(u2), one_minus_r = one_minus_r2 / (1 + r);
    Vec2T<T> sc = SinCos2Pi(u[0]), half = SinCos2Pi(u[0] / 2);
    T d1 = r * sc.y, d2 = r * sc.x;
    // Half chord a = sqrt((1 - d1)(1 + d1)), with 1 -+ d1 = (1 - r) + 2 r sin^2, cos^2(phi/2)
    T a = sqrt((one_minus_r + 2 * r * Sqr(half.x)) * (one_minus_r + 2 * r * Sqr(half.y)));
    // Squash the lower half-disk onto the projection of the visible hemisphere
    T s = (1 + wh.z) / 2;
    T p2 = (1 - s) * a + s * d2;
    // Lift: c = sqrt(a^2 - p2^2) = sqrt(s (a - d2)(2 (1 - s) a + s (a + d2))), with
    // (a - d2)(a + d2) = 1 - r^2 used for whichever factor would cancel
    T a_minus = d2 > 0 ? one_minus_r2 / (a + d2) : a - d2;
    T a_plus = d2 < 0 ? one_minus_r2 / (a - d2) : a + d2;
    T c = sqrt(s * a_minus * (2 * (1 - s) * a + s * a_plus));
    Vec3T<T> nh = d1 * t1 + p2 * t2 + c * wh;
    // nh.z = rho p2 + wh.z c cancels for p2 < 0; with rho^2 + wh.z^2 = 1 it equals
    // s (a + d2)(wh.z a - p2) / (wh.z c - rho p2), a product of non-negative factors
    if (p2 < 0) nh.z = s * a_plus * (wh.z * a - p2) / (wh.z * c - rho * p2);
    // Unstretch the normal back to the ellipsoid configuration
    return Normalize(Vec3T<T>(alpha_x * nh.x, alpha_y * nh.y, std::max(nh.z, T(0))));
  }
};

/// D(wm), pbrt-v4 eq. 9.16, with cos^4(theta)(1 + tan^2(theta)(cos^2 phi/ax^2 + sin^2 phi/ay^2))^2
/// written as (x^2/ax^2 + y^2/ay^2 + z^2)^2: no tangent, finite up to the horizon.
inline double TrowbridgeReitzD(const Vec3& wm, double ax, double ay) {
  if (wm.z < 0) return 0;
  double e = (Sqr(wm.x / ax) + Sqr(wm.y / ay) + Sqr(wm.z)) / glm::dot(wm, wm);
  return 1 / (Pi<double> * ax * ay * e * e);
}

/// The NDF sampling density D(wm) cos(theta_m), per steradian.
inline double TrowbridgeReitzPdf(const Vec3& wm, double ax, double ay) {
  return wm.z > 0 ? TrowbridgeReitzD(wm, ax, ay) * wm.z / glm::length(wm) : 0.0;
}

/// D_wi(wm) = G1(wi) max(0, wi . wm) D(wm) / wi.z per steradian (Heitz 2014), wi a unit vector.
/// G1(wi) / wi.z = 2 / (wi.z + sqrt(wi.z^2 + ax^2 wi.x^2 + ay^2 wi.y^2)) stays finite at grazing.
inline double TrowbridgeReitzVisiblePdf(const Vec3& wi, const Vec3& wm, double ax, double ay) {
  double cos_i = glm::dot(wi, wm) / glm::length(wm);
  if (wm.z < 0 || cos_i <= 0) return 0;
  double g1_over_cos = 2 / (wi.z + std::sqrt(Sqr(wi.z) + Sqr(ax * wi.x) + Sqr(ay * wi.y)));
  return g1_over_cos * cos_i * TrowbridgeReitzD(wm, ax, ay);
}

/// u of SampleWm: (cos, sin)(2 pi u1) is proportional to (wm.x / ax, wm.y / ay), and
/// u2 / (1 - u2) = (x^2/ax^2 + y^2/ay^2) / z^2.
inline Vec2 InvertTrowbridgeReitzSample(const Vec3& wm, double ax, double ay) {
  double a = std::atan2(wm.y / ay, wm.x / ax);
  if (a < 0) a += 2 * Pi<double>;
  double n = Sqr(wm.x / ax) + Sqr(wm.y / ay);
  return {std::min(a / (2 * Pi<double>), OneMinusEpsilon<double>),
          std::min(n / (n + Sqr(wm.z)), OneMinusEpsilon<double>)};
}

/// u of SampleVisibleWm: stretch wm back, read (d1, p2, c) in the frame of wh, undo the squash.
/// 1 - u2 = (a - d2)(a + d2) is formed from the same non-cancelling products as the forward map.
inline Vec2 InvertTrowbridgeReitzVisibleSample(const Vec3& wi, const Vec3& wm, double ax,
                                               double ay) {
  Vec3 wh = glm::normalize(Vec3(ax * wi.x, ay * wi.y, wi.z));
  double rho = std::hypot(wh.x, wh.y);
  Vec3 t1 = rho > 0 ? Vec3(-wh.y / rho, wh.x / rho, 0) : Vec3(1, 0, 0);
  Vec3 t2 = glm::cross(wh, t1);
  Vec3 nh = glm::normalize(Vec3(wm.x / ax, wm.y / ay, wm.z));
  double d1 = glm::dot(nh, t1), p2 = glm::dot(nh, t2), c = std::max(glm::dot(nh, wh), 0.0);
  // The half chord from the other two components: 1 - d1^2 would cancel near the rim
  double s = (1 + wh.z) / 2, a = std::hypot(p2, c);
  double d2 = (p2 - (1 - s) * a) / s;
  // a - d2 = (a - p2) / s and a + d2 = (wh.z a + p2) / s
  double a_minus_p2 = p2 > 0 ? c * c / (a + p2) : a - p2;
  double wa_plus_p2 = p2 >= 0 ? wh.z * a + p2 : nh.z * (wh.z * c - rho * p2) / (wh.z * a - p2);
  double one_minus_u2 = a_minus_p2 * wa_plus_p2 / (s * s);
  double phi = std::atan2(d2, d1);
  if (phi < 0) phi += 2 * Pi<double>;
  double u2 = one_minus_u2 > 0.5 ? d1 * d1 + d2 * d2 : 1 - one_minus_u2;
  return {std::min(phi / (2 * Pi<double>), OneMinusEpsilon<double>),
          std::clamp(u2, 0.0, OneMinusEpsilon<double>)};
}

inline constexpr ParamSpec kAlphaX{"alpha_x",           false, 1e-6, 10,  false, false,
                                   "roughness along x", {0.3}, 0.01, 1.5, true};
inline constexpr ParamSpec kAlphaY{"alpha_y",           false, 1e-6, 10,  false, false,
                                   "roughness along y", {0.3}, 0.01, 1.5, true};
/// Both GGX warps read the roughnesses at these slots
inline constexpr int kAlphaXSlot = 0, kAlphaYSlot = 1;

/// Roughnesses `warpreel check` tests, isotropic and anisotropic.
inline std::vector<WarpParams> RoughnessVariants(const WarpParams& defaults) {
  std::vector<WarpParams> out;
  for (auto [ax, ay] : {std::pair{0.05, 0.05}, {0.5, 0.5}, {1.0, 1.0}, {0.05, 0.6}, {0.8, 0.1}}) {
    out.push_back(defaults);
    out.back().scalar(kAlphaXSlot) = ax, out.back().scalar(kAlphaYSlot) = ay;
  }
  return out;
}

struct GgxNdf {
  static constexpr std::string_view kName = "ggx_ndf";
  static constexpr std::string_view kDescription =
      "phi = atan2(ay sin 2pi u1, ax cos 2pi u1), tan^2 theta = u2/((1-u2)(cos^2 phi/ax^2 + "
      "sin^2 phi/ay^2)); pdf D(m) cos(theta_m) per steradian";
  static constexpr Domain kDomain = Domain::Hemisphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 2> kParams{kAlphaX, kAlphaY};
  static_assert(ScalarSlot(kParams, "alpha_x") == kAlphaXSlot &&
                ScalarSlot(kParams, "alpha_y") == kAlphaYSlot);
  static std::vector<WarpParams> CheckVariants(const WarpParams& d) { return RoughnessVariants(d); }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return TrowbridgeReitz<T>{T(params.scalar(kAlphaXSlot)), T(params.scalar(kAlphaYSlot))}
        .SampleWm(Vec2T<T>(u[0], u[1]));
  }
  /// Sample<double> of n points (the i-th's uniforms at u + stride i): a keyframed roughness
  /// samples the same uniforms every frame, and each point's sin and cos of 2 pi u1 (a third of
  /// the work) are kept from the calling thread's last call, for as long as its u1 is the same.
  static void SampleEach(const double* u, int stride, int n, const WarpParams& params, Vec3* out);
  static double Pdf(const Vec3& wm, const WarpParams& params) {
    return TrowbridgeReitzPdf(wm, params.scalar(kAlphaXSlot), params.scalar(kAlphaYSlot));
  }
  static std::array<double, 4> Invert(const Vec3& wm, const WarpParams& params) {
    Vec2 u =
        InvertTrowbridgeReitzSample(wm, params.scalar(kAlphaXSlot), params.scalar(kAlphaYSlot));
    return {u.x, u.y, 0, 0};
  }
};

struct GgxVndf {
  static constexpr std::string_view kName = "ggx_vndf";
  static constexpr std::string_view kDescription =
      "visible normals of wi (Heitz 2018): disk phi = 2pi u1, r = sqrt(u2), squashed and lifted; "
      "pdf G1(wi) max(0, wi.m) D(m) / wi.z per steradian";
  static constexpr Domain kDomain = Domain::Hemisphere;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 3> kParams{kAlphaX, kAlphaY,
                                                    ParamSpec{"wi",
                                                              true,
                                                              -1e300,
                                                              1e300,
                                                              false,
                                                              false,
                                                              "view direction, z > 0 (normalized)",
                                                              {0.6, 0.0, 0.8}}};
  static_assert(ScalarSlot(kParams, "alpha_x") == kAlphaXSlot &&
                ScalarSlot(kParams, "alpha_y") == kAlphaYSlot);
  static constexpr int kWi = VectorSlot(kParams, "wi");
  /// The roughnesses, then views near the normal, grazing, grazing off the axes, anisotropic
  static std::vector<WarpParams> CheckVariants(const WarpParams& defaults) {
    std::vector<WarpParams> out = RoughnessVariants(defaults);
    auto view = [&](double ax, double ay, double theta_deg, double phi_deg) {
      double theta = theta_deg * Pi<double> / 180, phi = phi_deg * Pi<double> / 180;
      out.push_back(defaults);
      out.back().scalar(kAlphaXSlot) = ax, out.back().scalar(kAlphaYSlot) = ay;
      out.back().vector(kWi) = SphericalDirection(std::sin(theta), std::cos(theta), phi);
    };
    view(0.3, 0.3, 2, 0);
    view(0.3, 0.3, 80, 0);
    view(0.05, 0.6, 80, 45);
    view(0.8, 0.1, 60, 120);
    return out;
  }
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    Vec3T<T> wi = Normalize(Vec3T<T>(params.vector(kWi)));
    return TrowbridgeReitz<T>{T(params.scalar(kAlphaXSlot)), T(params.scalar(kAlphaYSlot))}
        .SampleVisibleWm(wi, Vec2T<T>(u[0], u[1]));
  }
  static double Pdf(const Vec3& wm, const WarpParams& params) {
    return TrowbridgeReitzVisiblePdf(glm::normalize(params.vector(kWi)), wm,
                                     params.scalar(kAlphaXSlot), params.scalar(kAlphaYSlot));
  }
  static std::array<double, 4> Invert(const Vec3& wm, const WarpParams& params) {
    Vec2 u =
        InvertTrowbridgeReitzVisibleSample(glm::normalize(params.vector(kWi)), wm,
                                           params.scalar(kAlphaXSlot), params.scalar(kAlphaYSlot));
    return {u.x, u.y, 0, 0};
  }
  static std::string Validate(const WarpParams& params) {
    // Bounded above too: normalizing (0, 0, 1e300) overflows to a zero vector (1e20 in float)
    double len = glm::length(params.vector(kWi));
    if (!(len > 1e-9 && len < 1e9) || !(params.vector(kWi).z > 0))
      return fmt::format(
          "wi = ({}, {}, {}) must be a direction above the surface (wi.z > 0), of length 1e-9 to "
          "1e9",
          params.vector(kWi).x, params.vector(kWi).y, params.vector(kWi).z);
    return {};
  }
};

}  // namespace warpreel
