#pragma once
// Uniform (and one deliberately non-uniform) sampling of the triangle p, q, r.
//
// Every map here produces barycentric weights (b_p, b_q, b_r), each >= 0 by construction (no
// weight is formed as a difference that could round below 0), and the world point
// p + b_q (q - p) + b_r (r - p): the edge vectors are small even when the vertices are far from
// the origin (offset 1e6), so the point keeps the precision of the triangle, not of its position.
#include <array>
#include <string>

#include <fmt/format.h>

#include "warps/warp.h"

namespace warpreel {

/// The seed's parallelogram fold-over: (u1, u2) uniform on the parallelogram p, q, r, q + r - p;
/// the half beyond the diagonal qr is reflected back through its centre. The test and the flip
/// use the same rounded b_p = (1 - u1) - u2, so the flipped b_p = -that is never negative.
template <typename T>
Vec3T<T> SampleTriangleFold(Vec2T<T> u) {
  T b0 = (T(1) - u[0]) - u[1];
  if (b0 < 0) return {-b0, T(1) - u[0], T(1) - u[1]};
  return {b0, u[0], u[1]};
}
/// The fold is two-to-one; this returns the preimage in the un-flipped half u1 + u2 <= 1.
inline Vec2 InvertTriangleFoldSample(Vec2 b) {
  return b;
}

/// The seed's first attempt: b_p = u1, b_q = u2 (1 - u1), b_r = (1 - u1)(1 - u2). Not uniform:
/// its Jacobian is (1 - u1) 2A, so its true density is 1 / ((1 - b_p) 2A).
template <typename T>
Vec3T<T> SampleTriangleBarycentricNaive(Vec2T<T> u) {
  T rest = T(1) - u[0];
  return {u[0], u[1] * rest, (T(1) - u[1]) * rest};
}
inline Vec2 InvertTriangleBarycentricNaiveSample(Vec2 b) {
  double rest = b.x + b.y;  // 1 - u1
  return {1 - rest, rest > 0 ? b.x / rest : 0.0};
}

/// The seed's corrected map, u1 replaced by 1 - sqrt(1 - u1) so the Jacobian is constant:
/// b_p = 1 - s, b_q = u2 s, b_r = (1 - u2) s with s = sqrt(1 - u1).
template <typename T>
Vec3T<T> SampleTriangleBarycentricSqrt(Vec2T<T> u) {
  T s = sqrt(T(1) - u[0]);
  return {T(1) - s, u[1] * s, (T(1) - u[1]) * s};
}
inline Vec2 InvertTriangleBarycentricSqrtSample(Vec2 b) {
  double s = b.x + b.y;
  return {OneMinusSqr(s), s > 0 ? b.x / s : 0.0};
}

/// Heitz 2019, "A Low-Distortion Map Between Triangle and Square": the smaller coordinate is
/// halved and subtracted from the larger (pbrt-v4 SampleUniformTriangle); b_r = 1 - max(u1, u2).
template <typename T>
Vec3T<T> SampleTriangleLowDistortion(Vec2T<T> u) {
  if (u[0] < u[1]) {
    T b0 = u[0] / 2;
    return {b0, u[1] - b0, T(1) - u[1]};
  }
  T b1 = u[1] / 2;
  return {u[0] - b1, b1, T(1) - u[0]};
}
inline Vec2 InvertTriangleLowDistortionSample(Vec2 b) {
  double b0 = 1 - b.x - b.y, b1 = b.x;
  if (b0 > b1) return {b0 + b1, 2 * b1};  // the u1 >= u2 branch: b0 = u1 - u2/2, b1 = u2/2
  return {2 * b0, b0 + b1};
}

inline constexpr std::array<ParamSpec, 3> kTriangleParams{
    {{"p", true, -1e300, 1e300, false, false, "first vertex", {-1.0, -0.8, 0.0}},
     {"q", true, -1e300, 1e300, false, false, "second vertex", {1.0, -0.8, 0.0}},
     {"r", true, -1e300, 1e300, false, false, "third vertex", {-0.2, 0.9, 0.0}}}};
inline constexpr int kP = VectorSlot(kTriangleParams, "p"), kQ = VectorSlot(kTriangleParams, "q"),
                     kR = VectorSlot(kTriangleParams, "r");
/// The vertices p, q, r of a stage on the triangle domain.
inline std::array<Vec3, 3> TriangleVertices(const WarpParams& params) {
  return {params.vector(kP), params.vector(kQ), params.vector(kR)};
}

/// The triangle of a stage: vertices, edges from p, and the plane's normal n = e1 x e2 (|n| = 2A).
struct TriangleGeometry {
  Vec3 p, e1, e2, n;
  explicit TriangleGeometry(const WarpParams& params)
      : p(params.vector(kP)),
        e1(params.vector(kQ) - params.vector(kP)),
        e2(params.vector(kR) - params.vector(kP)),
        n(glm::cross(e1, e2)) {}
  double Area() const { return glm::length(n) / 2; }
  double LongestEdge() const {
    return std::max({glm::length(e1), glm::length(e2), glm::length(e2 - e1)});
  }
  /// Barycentric weights (b_q, b_r) of x projected on the plane, and x's height above it.
  Vec3 Barycentric(const Vec3& x) const {
    Vec3 d = x - p;
    double n2 = glm::dot(n, n);
    return {glm::dot(glm::cross(d, e2), n) / n2, glm::dot(glm::cross(e1, d), n) / n2,
            glm::dot(d, n) / std::sqrt(n2)};
  }
  /// Points within rounding of the triangle count as inside: 1e-6 of its size for float samples
  /// near the origin, plus the double rounding of its position. (A float sample of a unit
  /// triangle at 1e6 lands up to 0.03 off it, float spacing there being 0.06: its pdf is 0.)
  double Tolerance() const {
    double scale = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + LongestEdge();
    return 8 * double(std::numeric_limits<float>::epsilon()) +
           16 * std::numeric_limits<double>::epsilon() * scale / LongestEdge();
  }
  double Pdf(const Vec3& x) const {
    Vec3 b = Barycentric(x);
    double tol = Tolerance();
    bool inside =
        b.x >= -tol && b.y >= -tol && b.x + b.y <= 1 + tol && std::abs(b.z) <= tol * LongestEdge();
    return inside ? 1 / Area() : 0.0;
  }
  std::array<double, 4> Invert(const Vec3& x, Vec2 (*invert)(Vec2)) const {
    Vec3 b = Barycentric(x);
    // Clamp rounding residue into the triangle before inverting
    Vec2 bc(std::max(b.x, 0.0), std::max(b.y, 0.0));
    if (bc.x + bc.y > 1) bc /= bc.x + bc.y;
    Vec2 u = invert(bc);
    auto unit = [](double v) { return std::clamp(v, 0.0, OneMinusEpsilon<double>); };
    return {unit(u.x), unit(u.y), 0, 0};
  }
};

/// A triangle is degenerate when its height is below float precision of its longest edge:
/// collinear or repeated vertices, or a sliver no float sample could resolve.
inline std::string ValidateTriangle(const WarpParams& params) {
  TriangleGeometry t(params);
  double edge = t.LongestEdge();
  if (!(2 * t.Area() > 1e-7 * edge * edge))
    return fmt::format(
        "triangle p = ({}, {}, {}), q = ({}, {}, {}), r = ({}, {}, {}) is degenerate (collinear or "
        "repeated vertices): its area {:.3g} is below 5e-8 times its longest edge squared ({:.3g})",
        params.vector(kP).x, params.vector(kP).y, params.vector(kP).z, params.vector(kQ).x,
        params.vector(kQ).y, params.vector(kQ).z, params.vector(kR).x, params.vector(kR).y,
        params.vector(kR).z, t.Area(), edge * edge);
  return {};
}

/// World point p + b_q (q - p) + b_r (r - p), edges formed in double (exact for nearby vertices).
template <typename T>
Vec3T<T> TrianglePoint(Vec3T<T> b, const WarpParams& params) {
  Vec3T<T> e1(params.vector(kQ) - params.vector(kP)), e2(params.vector(kR) - params.vector(kP));
  return Vec3T<T>(params.vector(kP)) + b.y * e1 + b.z * e2;
}

/// The shared part of the four triangle warps; Map supplies the barycentric map and its inverse.
template <typename Map>
struct TriangleWarp {
  static constexpr Domain kDomain = Domain::Triangle;
  static constexpr int kDimension = 2;
  static constexpr auto kParams = kTriangleParams;
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& params) {
    return TrianglePoint(Map::template Barycentric<T>(Vec2T<T>(u[0], u[1])), params);
  }
  static double Pdf(const Vec3& x, const WarpParams& params) {
    return TriangleGeometry(params).Pdf(x);
  }
  static std::array<double, 4> Invert(const Vec3& x, const WarpParams& params) {
    return TriangleGeometry(params).Invert(x, Map::InvertBarycentric);
  }
  static std::string Validate(const WarpParams& params) { return ValidateTriangle(params); }
  /// Skinny (aspect about 25:1) and tilted out of the xy plane
  static std::vector<WarpParams> CheckVariants(WarpParams p) {
    p.vector(kP) = {0, 0, 0};
    p.vector(kQ) = {2, 0.1, 0.3};
    p.vector(kR) = {1.2, 0.1, 0.25};
    return {p};
  }
};

struct TriangleFold : TriangleWarp<TriangleFold> {
  static constexpr std::string_view kName = "triangle_fold";
  static constexpr std::string_view kDescription =
      "p + u1 (q-p) + u2 (r-p), folded to (1-u1, 1-u2) when u1 + u2 > 1; pdf 1/A per area";
  template <typename T>
  static Vec3T<T> Barycentric(Vec2T<T> u) {
    return SampleTriangleFold(u);
  }
  static Vec2 InvertBarycentric(Vec2 b) { return InvertTriangleFoldSample(b); }
};

struct TriangleBarycentricNaive : TriangleWarp<TriangleBarycentricNaive> {
  static constexpr std::string_view kName = "triangle_barycentric_naive";
  static constexpr std::string_view kDescription =
      "u1 p + u2 (1-u1) q + (1-u1)(1-u2) r; NOT uniform (density 1/((1-b_p) 2A)), pdf claims 1/A";
  static constexpr bool kExpectedToFailCheck = true;
  template <typename T>
  static Vec3T<T> Barycentric(Vec2T<T> u) {
    return SampleTriangleBarycentricNaive(u);
  }
  static Vec2 InvertBarycentric(Vec2 b) { return InvertTriangleBarycentricNaiveSample(b); }
};

/// The density the naive map really samples, per area: 1 / ((1 - b_p) 2A).
inline double TriangleBarycentricNaiveTruePdf(const Vec3& x, const WarpParams& params) {
  TriangleGeometry t(params);
  if (t.Pdf(x) == 0) return 0;
  Vec3 b = t.Barycentric(x);
  return 1 / ((b.x + b.y) * 2 * t.Area());
}

struct TriangleBarycentricSqrt : TriangleWarp<TriangleBarycentricSqrt> {
  static constexpr std::string_view kName = "triangle_barycentric_sqrt";
  static constexpr std::string_view kDescription =
      "s = sqrt(1-u1): (1-s) p + u2 s q + (1-u2) s r; pdf 1/A per area";
  template <typename T>
  static Vec3T<T> Barycentric(Vec2T<T> u) {
    return SampleTriangleBarycentricSqrt(u);
  }
  static Vec2 InvertBarycentric(Vec2 b) { return InvertTriangleBarycentricSqrtSample(b); }
};

struct TriangleLowDistortion : TriangleWarp<TriangleLowDistortion> {
  static constexpr std::string_view kName = "triangle_low_distortion";
  static constexpr std::string_view kDescription =
      "Heitz 2019 low-distortion map: halve the smaller of u1, u2, subtract it; pdf 1/A per area";
  template <typename T>
  static Vec3T<T> Barycentric(Vec2T<T> u) {
    return SampleTriangleLowDistortion(u);
  }
  static Vec2 InvertBarycentric(Vec2 b) { return InvertTriangleLowDistortionSample(b); }
};

}  // namespace warpreel
