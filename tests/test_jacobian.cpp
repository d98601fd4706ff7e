// The exact Jacobians of the built-in warps (dual numbers, Warp::derivatives) and the pointwise
// test of issue 18 item 4: pdf(x(u)) |J(u)| is the constant number of preimages of x, to 1e-9.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "math/dual.h"
#include "math/rng.h"
#include "stats/chi2.h"
#include "warps/disk.h"
#include "warps/gaussian.h"
#include "warps/hemisphere.h"
#include "warps/microfacet.h"
#include "warps/phase.h"
#include "warps/square.h"
#include "warps/triangle.h"
#include "warps/warp.h"

namespace warpreel {
namespace {

using Real = long double;
using Map = std::function<Vec3T<Real>(const std::array<Real, 3>&)>;
using Columns = std::array<Vec3, 3>;

/// The long double version of a warp, where its Sample compiles for long double (the per-axis
/// inverse CDF warps call double-only code: they are differentiated in double).
template <typename W>
Map LongDoubleMap(const WarpParams& params) {
  return
      [params](const std::array<Real, 3>& u) { return W::template Sample<Real>(u.data(), params); };
}
template <typename... W>
Map FindLongDoubleMap(std::string_view name, const WarpParams& params) {
  Map map;
  ((name == W::kName ? (void)(map = LongDoubleMap<W>(params)) : (void)0), ...);
  return map;
}
Map MapOf(const Warp& warp, const WarpParams& params) {
  Map map =
      FindLongDoubleMap<Square, Cube, UniformDiskPolar, UniformDiskConcentric, UniformHemisphere,
                        CosineHemisphere, UniformSphere, Exponential, Rayleigh, BoxMuller,
                        TriangleFold, TriangleBarycentricNaive, TriangleBarycentricSqrt,
                        TriangleLowDistortion, GgxNdf, GgxVndf, HenyeyGreenstein, VonMisesFisher>(
          warp.name(), params);
  if (map) return map;
  return [&warp, params](const std::array<Real, 3>& u) {
    const double ud[4] = {double(u[0]), double(u[1]), double(u[2]), 0};
    return Vec3T<Real>(warp.sample(std::span<const double>(ud, 4), params));
  };
}

/// dx/du_i by central differences at steps h, h/2, ..., extrapolated (Richardson) to h -> 0:
/// error O(h^10) and the map's rounding over the smallest step.
Columns RichardsonColumns(const Map& map, const std::array<double, 4>& u, int d) {
  constexpr int kLevels = 5;
  Columns out{};
  for (int i = 0; i < d; ++i) {
    Vec3T<Real> table[kLevels];
    Real h = 1.0L / 128;
    for (int level = 0; level < kLevels; ++level, h /= 2) {
      std::array<Real, 3> up{Real(u[0]), Real(u[1]), Real(u[2])}, down = up;
      up[i] += h, down[i] -= h;
      table[level] = (map(up) - map(down)) / (2 * h);
      // Eliminate the h^2, h^4, ... terms against the coarser steps
      Real factor = 4;
      for (int k = level - 1; k >= 0; --k, factor *= 4)
        table[k] = table[k + 1] + (table[k + 1] - table[k]) / (factor - 1);
    }
    out[i] = Vec3(table[0]);
  }
  return out;
}

/// The largest difference between two sets of columns, relative to the largest column.
double ColumnError(const Columns& a, const Columns& b, int d) {
  double scale = 0, error = 0;
  for (int i = 0; i < d; ++i) {
    scale = std::max(scale, glm::length(b[i]));
    error = std::max(error, glm::length(a[i] - b[i]));
  }
  return error / scale;
}

/// The defaults and the settings `warpreel check` tests.
std::vector<WarpParams> Variants(const Warp& warp) {
  std::vector<WarpParams> out = {warp.defaults()};
  for (const WarpParams& p : warp.check_variants()) out.push_back(p);
  return out;
}

std::string Describe(const Warp& w, const WarpParams& p) {
  return std::string(w.name()) + " " + DescribeParams(w, p);
}

std::string Str(const std::array<double, 4>& u, int d) {
  std::string s = "(";
  for (int i = 0; i < d; ++i) s += fmt::format("{}{:.17g}", i ? ", " : "", u[i]);
  return s + ")";
}

/// u where every built-in map is smooth over a stencil of +-1/128: inside [0.05, 0.95], away
/// from the branch lines u1 = u2 (low distortion, concentric) and u1 + u2 = 1 (the fold), and
/// from u = 0.075 and 0.925, where AS241 changes rational function (PPND7's pieces meet only
/// to its 1e-7 accuracy, a step that differences of 1/128 would take for a slope).
std::vector<std::array<double, 4>> SmoothPoints(int count) {
  Pcg32 rng(18);
  std::vector<std::array<double, 4>> out;
  while (int(out.size()) < count) {
    std::array<double, 4> u{};
    for (double& x : u) x = 0.05 + 0.9 * rng.NextDouble();
    if (std::abs(u[0] - u[1]) < 0.03 || std::abs(u[0] + u[1] - 1) < 0.03) continue;
    if (std::any_of(u.begin(), u.end(), [](double x) {
          return std::abs(x - 0.075) < 0.01 || std::abs(x - 0.925) < 0.01;
        }))
      continue;
    out.push_back(u);
  }
  return out;
}

/// A grid of (0, 1)^d with cells' centres, points near 0 and 1- on every axis, and random u.
std::vector<std::array<double, 4>> PointwisePoints(int d) {
  std::vector<double> axis = {1e-9, 1e-6, 1e-3, 1 - 1e-3, 1 - 1e-6, 1 - 1e-9};
  const int n = d == 2 ? 64 : 16;
  for (int i = 0; i < n; ++i) axis.push_back((i + 0.5) / n);
  std::vector<std::array<double, 4>> out;
  std::size_t total = 1;
  for (int k = 0; k < d; ++k) total *= axis.size();
  for (std::size_t index = 0; index < total; ++index) {
    std::array<double, 4> u{};
    for (std::size_t k = 0, rest = index; k < std::size_t(d); ++k, rest /= axis.size())
      u[k] = axis[rest % axis.size()];
    out.push_back(u);
  }
  Pcg32 rng(4);
  for (int i = 0; i < 2000; ++i) {
    std::array<double, 4> u{};
    for (int k = 0; k < d; ++k) u[k] = std::max(rng.NextDouble(), 1e-12);
    out.push_back(u);
  }
  return out;
}

struct Ratios {
  double min = 1e300, max = -1e300;
  std::array<double, 4> u_min{}, u_max{};
};

/// pdf(x(u)) |J(u)| over the points, with the Jacobian from derivatives(), optionally spoiled.
Ratios PointwiseRatios(const Warp& warp, const WarpParams& params,
                       const std::function<double(const Vec3&)>& pdf,
                       const std::function<void(Columns&)>& spoil = {}) {
  Ratios r;
  for (const std::array<double, 4>& u : PointwisePoints(warp.dimension())) {
    std::span<const double> us(u.data(), 4);
    std::optional<Columns> dx = warp.derivatives(us, params);
    REQUIRE(dx);
    if (spoil) spoil(*dx);
    const double ratio = pdf(warp.sample(us, params)) * JacobianDeterminant(warp.domain(), *dx);
    if (!(ratio >= r.min)) r.min = ratio, r.u_min = u;  // NaN lands here and stays reported
    if (!(ratio <= r.max)) r.max = ratio, r.u_max = u;
  }
  return r;
}

/// The tolerance of the pointwise test: 1e-9 where the map is computed to double precision.
/// gaussian_inverse_cdf_3d_fast's map is Phi^-1 only to 1e-7 (AS241 PPND7), so its exact
/// Jacobian against the exact normal density agrees only to that approximation's error.
double PointwiseTolerance(const Warp& warp) {
  return warp.name() == "gaussian_inverse_cdf_3d_fast" ? 2e-5 : 1e-9;
}

TEST_CASE("dual-number derivatives equal Richardson-extrapolated central differences",
          "[jacobian]") {
  const std::vector<std::array<double, 4>> points = SmoothPoints(300);
  int warps = 0;
  for (const Warp* warp : AllWarps()) {
    const int d = warp->dimension();
    if (d == 4) continue;
    ++warps;
    for (const WarpParams& params : Variants(*warp)) {
      const Map map = MapOf(*warp, params);
      double worst = 0;
      std::array<double, 4> worst_u{};
      for (const std::array<double, 4>& u : points) {
        std::optional<Columns> dual =
            warp->derivatives(std::span<const double>(u.data(), 4), params);
        REQUIRE(dual);
        const double e = ColumnError(*dual, RichardsonColumns(map, u, d), d);
        if (!(e <= worst)) worst = e, worst_u = u;
      }
      INFO(Describe(*warp, params) << ": worst at u = " << Str(worst_u, d));
      CHECK(worst <= 1e-10);
    }
  }
  CHECK(warps == 20);
}

TEST_CASE("the comparison rejects a derivative off by 1e-8", "[jacobian]") {
  const Warp* warp = FindWarp("ggx_vndf");
  const WarpParams params = warp->defaults();
  const std::array<double, 4> u = SmoothPoints(1)[0];
  Columns dual = *warp->derivatives(std::span<const double>(u.data(), 4), params);
  const Columns reference = RichardsonColumns(MapOf(*warp, params), u, 2);
  CHECK(ColumnError(dual, reference, 2) <= 1e-10);
  dual[1] *= 1 + 1e-8;
  CHECK(ColumnError(dual, reference, 2) > 1e-10);
}

TEST_CASE("a warp of four uniforms has no square Jacobian and gives no derivatives", "[jacobian]") {
  const Warp* warp = FindWarp("gaussian_box_muller_3d");
  const std::array<double, 4> u{0.3, 0.6, 0.2, 0.7};
  CHECK_FALSE(warp->derivatives(std::span<const double>(u.data(), 4), warp->defaults()));
}

// Issue 18 item 4: the ratio is 1 where pdf and map agree, and a constant integer k for a
// k-to-1 map. The fold-over sends both halves of the square, u1 + u2 < 1 and its reflection,
// onto the triangle: |dx/du1 x dx/du2| = |e1 x e2| = 2A, pdf 1/A, so its ratio is 2.
TEST_CASE("pdf(x(u)) |J(u)| is the number of preimages, to 1e-9, for every built-in warp",
          "[jacobian]") {
  for (const Warp* warp : AllWarps()) {
    if (warp->dimension() == 4 || warp->expected_to_fail_check()) continue;
    const double preimages = warp->name() == "triangle_fold" ? 2 : 1;
    const double tolerance = PointwiseTolerance(*warp);
    for (const WarpParams& params : Variants(*warp)) {
      const Ratios r =
          PointwiseRatios(*warp, params, [&](const Vec3& x) { return warp->pdf(x, params); });
      INFO(Describe(*warp, params)
           << ": pdf |J| from " << fmt::format("{:.17g}", r.min)
           << " at u = " << Str(r.u_min, warp->dimension()) << " to "
           << fmt::format("{:.17g}", r.max) << " at u = " << Str(r.u_max, warp->dimension()));
      CHECK(std::abs(r.min / preimages - 1) <= tolerance);
      CHECK(std::abs(r.max / preimages - 1) <= tolerance);
    }
  }
}

// The seed's naive map: |J| = (1 - u1) 2A, so the claimed 1/A gives 2 (1 - u1), from 2 down to
// 0, while the density it really samples, 1 / ((1 - b_p) 2A), gives 1. That density reads
// 1 - b_p back from the world point, which keeps only absolute precision: 6e-8 relative at
// u1 = 1 - 1e-9, hence its looser bound.
TEST_CASE("triangle_barycentric_naive's claimed pdf does not match its map; its true one does",
          "[jacobian]") {
  const Warp* warp = FindWarp("triangle_barycentric_naive");
  REQUIRE(warp->expected_to_fail_check());
  for (const WarpParams& params : Variants(*warp)) {
    INFO(Describe(*warp, params));
    const Ratios claimed =
        PointwiseRatios(*warp, params, [&](const Vec3& x) { return warp->pdf(x, params); });
    CHECK(claimed.max - claimed.min > 1.9);
    CHECK(std::abs(claimed.max - 2 * (1 - claimed.u_max[0])) <= 1e-9);
    CHECK(std::abs(claimed.min - 2 * (1 - claimed.u_min[0])) <= 1e-9);
    const Ratios truth = PointwiseRatios(
        *warp, params, [&](const Vec3& x) { return TriangleBarycentricNaiveTruePdf(x, params); });
    CHECK(std::abs(truth.min - 1) <= 1e-6);
    CHECK(std::abs(truth.max - 1) <= 1e-6);
  }
}

TEST_CASE("the pointwise test fails for a Jacobian off by 1e-8", "[jacobian]") {
  for (std::string_view name : {"cosine_hemisphere", "box_muller", "gaussian_inverse_cdf_3d"}) {
    const Warp* warp = FindWarp(name);
    const WarpParams params = warp->defaults();
    auto pdf = [&](const Vec3& x) { return warp->pdf(x, params); };
    const Ratios spoiled =
        PointwiseRatios(*warp, params, pdf, [](Columns& dx) { dx[0] *= 1 + 1e-8; });
    INFO(name);
    CHECK(std::abs(spoiled.max - 1) > 1e-9);
  }
}

/// Each elementary function of Dual against a central difference of its double version.
TEST_CASE("Dual's elementary functions have the derivatives of their double versions",
          "[jacobian]") {
  using D = Dual<2>;
  auto check = [](const char* name, auto f, double x, double y = 0.7, double h = 1e-5,
                  double tolerance = 1e-8) {
    const D dx = D::Variable(x, 0), dy = D::Variable(y, 1);
    const D r = f(dx, dy);
    auto value = [&](double a, double b) { return ValueOf(f(D(a), D(b))); };
    // Divided by the steps as rounded: near 1, x + h is not exact
    const double fx = (value(x + h, y) - value(x - h, y)) / ((x + h) - (x - h));
    const double fy = (value(x, y + h) - value(x, y - h)) / ((y + h) - (y - h));
    INFO(name << " at " << x << ", " << y << ": " << r.d[0] << " vs " << fx << ", " << r.d[1]
              << " vs " << fy);
    CHECK(r.v == value(x, y));
    CHECK(std::abs(r.d[0] - fx) <= tolerance * std::max(1.0, std::abs(fx)));
    CHECK(std::abs(r.d[1] - fy) <= tolerance * std::max(1.0, std::abs(fy)));
  };
  for (double x : {-0.6, 0.3, 0.8}) {
    check(
        "sin", [](D a, D) { return sin(a); }, x);
    check(
        "cos", [](D a, D) { return cos(a); }, x);
    check(
        "tan", [](D a, D) { return tan(a); }, x);
    check(
        "asin", [](D a, D) { return asin(a); }, x);
    check(
        "acos", [](D a, D) { return acos(a); }, x);
    check(
        "atan", [](D a, D) { return atan(a); }, x);
    check(
        "exp", [](D a, D) { return exp(a); }, x);
    check(
        "expm1", [](D a, D) { return expm1(a); }, x);
    check(
        "log1p", [](D a, D) { return log1p(a); }, x);
    check(
        "cbrt", [](D a, D) { return cbrt(a); }, x);
    check(
        "abs", [](D a, D) { return abs(a); }, x);
    check(
        "atan2", [](D a, D b) { return atan2(a, b); }, x);
    check(
        "hypot", [](D a, D b) { return hypot(a, b); }, x);
    check(
        "copysign", [](D a, D b) { return copysign(b, a); }, x);
    check(
        "arithmetic", [](D a, D b) { return (a * b - 2 * a) / (b + 3) - a / 4 + 1; }, x);
    check(
        "min, max, clamp",
        [](D a, D b) { return std::min(a, b) * std::max(a, b) + std::clamp(a, D(-0.5), b); }, x);
    check(
        "floor, nearbyint", [](D a, D b) { return floor(4 * a) + nearbyint(3 * b) + a; }, x);
  }
  for (double x : {0.2, 1.5, 7.0}) {
    check(
        "sqrt", [](D a, D) { return sqrt(a); }, x);
    check(
        "log", [](D a, D) { return log(a); }, x);
    check(
        "pow", [](D a, D) { return pow(a, 2.5); }, x);
  }
  for (double u : {1e-9, 0.01, 0.3, 0.5, 0.97, 1 - 1e-9}) {
    // A step relative to the distance to the nearer end, where the quantile bends
    const double h = 1e-4 * std::min(u, 1 - u);
    check(
        "InverseNormalCdf", [](D a, D) { return InverseNormalCdf(a); }, u, 0.7, h, 1e-7);
    check(
        "InverseNormalCdfFast", [](D a, D) { return InverseNormalCdfFast(a); }, u, 0.7, h, 1e-7);
    // PPND16 is Phi^-1 to 1e-16: its derivative is 1 / phi(x)
    const double x = InverseNormalCdf(u);
    CHECK(std::abs(InverseNormalCdfDerivative(u) * NormalPdf(x) - 1) <= 1e-12);
  }
}

}  // namespace
}  // namespace warpreel
