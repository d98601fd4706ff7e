// Properties every registered warp must have (round trip, unit mass, the change-of-variables
// identity, finite in-domain samples at the extremes) and the numerical traps the issue names.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <bit>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "stats/chi2.h"
#include "warps/microfacet.h"
#include "warps/normal_cdf.h"
#include "warps/triangle.h"
#include "warps/warp.h"

namespace warpreel {
namespace {

constexpr float kOneMinusF = OneMinusEpsilon<float>;
constexpr double kOneMinusD = OneMinusEpsilon<double>;

/// A parameter by name, as a scene sets it.
template <class P>
auto& S(P& p, std::string_view name) {
  return *p.Scalar(name);
}
template <class P>
auto& V(P& p, std::string_view name) {
  return *p.Vector(name);
}

/// Parameter sets per warp: the defaults plus the extremes the issue lists.
std::vector<WarpParams> ParamSets(std::string_view name) {
  std::vector<WarpParams> sets;
  auto with = [&](auto set) {
    WarpParams p = FindWarp(name)->defaults();
    set(p), sets.push_back(p);
  };
  std::vector<std::pair<double, double>> alphas = {{1e-4, 1e-4}, {0.05, 0.05}, {0.5, 0.5}, {1, 1},
                                                   {1, 1e-4},    {1e-4, 1},    {0.3, 0.1}};
  if (name == "exponential" || name == "rayleigh") {
    for (double rate : {1.0, 0.1, 10.0, 1e-6, 1e6})
      with([&](WarpParams& p) { S(p, "rate") = rate; });
  } else if (name == "ggx_ndf") {
    for (auto [ax, ay] : alphas)
      with([&](WarpParams& p) { S(p, "alpha_x") = ax, S(p, "alpha_y") = ay; });
  } else if (name == "ggx_vndf") {
    for (auto [ax, ay] : alphas)
      for (Vec3 wi : {Vec3(0, 0, 1), Vec3(0.6, 0, 0.8), Vec3(1, 0, 1e-6), Vec3(-0.3, 0.7, 1e-6),
                      Vec3(-0.5, -0.5, 0.2)})
        with([&](WarpParams& p) {
          S(p, "alpha_x") = ax, S(p, "alpha_y") = ay, V(p, "wi") = glm::normalize(wi);
        });
  } else if (name == "henyey_greenstein") {
    for (double g : {0.0, 0.3, -0.3, 0.9, -0.9, 0.999, -0.999})
      with([&](WarpParams& p) { S(p, "g") = g; });
  } else if (name == "von_mises_fisher") {
    for (double k : {0.0, 1e-8, 1.0, 5.0, 1e4}) with([&](WarpParams& p) { S(p, "kappa") = k; });
  } else if (name.starts_with("triangle_")) {
    with([](WarpParams&) {});
    with([](WarpParams& p) {
      V(p, "p") = {0.3, -2, 1}, V(p, "q") = {1.5, 0.4, -0.7}, V(p, "r") = {-1, 1, 2};
    });
    with([](WarpParams& p) {
      V(p, "p") = {0, 0, 0}, V(p, "q") = {10, 0, 0}, V(p, "r") = {-3, 0.01, 0};
    });
    with([](WarpParams& p) { V(p, "p") += 1e6, V(p, "q") += 1e6, V(p, "r") += 1e6; });
  } else {
    sets.push_back(FindWarp(name)->defaults());
  }
  return sets;
}

std::string Describe(const Warp& w, const WarpParams& p) {
  return std::string(w.name()) + " " + DescribeParams(w, p);
}

template <typename V>
std::string Str(const V& v, int n) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += fmt::format("{}{:.17g}", i ? ", " : "", double(v[i]));
  return s + ")";
}

/// Calls f(w, params, label) for every warp and parameter set.
void ForEachCase(const std::function<void(const Warp&, const WarpParams&, const std::string&)>& f) {
  for (const Warp* w : AllWarps())
    for (const WarpParams& p : ParamSets(w->name())) {
      REQUIRE(w->validate(p) == "");
      f(*w, p, Describe(*w, p));
    }
}

/// All points of {values}^d.
std::vector<std::array<double, 4>> Lattice(const std::vector<double>& values, int d) {
  std::vector<std::array<double, 4>> out;
  size_t n = values.size(), total = 1;
  for (int i = 0; i < d; ++i) total *= n;
  for (size_t k = 0; k < total; ++k) {
    std::array<double, 4> u{0, 0, 0, 0};
    for (size_t i = 0, rest = k; i < size_t(d); ++i, rest /= n) u[i] = values[rest % n];
    out.push_back(u);
  }
  return out;
}

/// A triangle far from the origin relative to its size, where float cannot place points on it.
bool FarTriangle(const WarpParams& p) {
  return glm::length(V(p, "p")) > 1e3 * TriangleGeometry(p).LongestEdge();
}

/// Barycentrics (b_q, b_r) and the height of x for the triangle of p.
Vec3 TriangleCoords(const WarpParams& p, const Vec3& x) {
  return TriangleGeometry(p).Barycentric(x);
}

/// Whether x lies in the warp's domain, with a tolerance for rounding in T.
template <typename T>
bool InDomain(const Warp& w, const WarpParams& p, const Vec3& x) {
  double eps = std::numeric_limits<T>::epsilon();
  auto unit = [](double v) { return v >= 0 && v < 1; };
  switch (w.domain()) {
    case Domain::Square:
      return unit(x.x) && unit(x.y) && x.z == 0;
    case Domain::Cube:
      return unit(x.x) && unit(x.y) && unit(x.z);
    case Domain::Disk:
      return x.x * x.x + x.y * x.y <= 1 + 8 * eps && x.z == 0;
    case Domain::Hemisphere:
      return std::abs(glm::length(x) - 1) <= 1e-6 && x.z >= 0;
    case Domain::Sphere:
      return std::abs(glm::length(x) - 1) <= 1e-6;
    case Domain::Strip:
      return unit(x.x) && x.y >= 0 && x.z == 0;
    case Domain::Plane:
      return x.z == 0;
    case Domain::Space:
      return true;
    case Domain::Triangle: {
      TriangleGeometry t(p);
      double scale =
          std::max({std::abs(V(p, "p").x), std::abs(V(p, "p").y), std::abs(V(p, "p").z)}) +
          t.LongestEdge();
      double tol = 8 * eps * scale / t.LongestEdge();
      Vec3 b = t.Barycentric(x);
      return b.x >= -tol && b.y >= -tol && b.x + b.y <= 1 + tol &&
             std::abs(b.z) <= tol * t.LongestEdge();
    }
  }
  return false;
}

bool Finite(const Vec3& x) {
  return std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z);
}

template <typename T>
Vec3 SampleAs(const Warp& w, const std::array<double, 4>& u, const WarpParams& p) {
  std::array<T, 4> ut{T(u[0]), T(u[1]), T(u[2]), T(u[3])};
  return Vec3(w.sample(std::span<const T>(ut), p));
}

TEST_CASE("every warp is finite, in its domain and of positive density at the extremes",
          "[warps]") {
  std::vector<double> dvals = {0, 0.25, 0.5, 0.75, double(kOneMinusF), kOneMinusD};
  std::vector<double> fvals = {0, 0.25, 0.5, 0.75, double(kOneMinusF)};
  ForEachCase([&](const Warp& w, const WarpParams& p, const std::string& label) {
    int failures = 0;
    // Float points near a unit triangle at 1e6 are 0.06 apart: inside within that, but off it
    bool float_pdf = !(w.domain() == Domain::Triangle && FarTriangle(p));
    auto check = [&](const Vec3& x, const std::array<double, 4>& u, const char* type, bool in) {
      double pdf = w.pdf(x, p);
      bool skip_pdf = type[0] == 'f' && !float_pdf;
      if (Finite(x) && in && (skip_pdf || (std::isfinite(pdf) && pdf > 0))) return;
      if (++failures <= 3)
        FAIL_CHECK(fmt::format("{} [{}]: u = {} -> x = {}, pdf {}{}", label, type,
                               Str(u, w.dimension()), Str(x, 3), pdf, in ? "" : ", outside"));
    };
    for (const auto& u : Lattice(dvals, w.dimension())) {
      Vec3 x = SampleAs<double>(w, u, p);
      check(x, u, "double", InDomain<double>(w, p, x));
    }
    for (const auto& u : Lattice(fvals, w.dimension())) {
      Vec3 x = SampleAs<float>(w, u, p);
      check(x, u, "float", InDomain<float>(w, p, x));
    }
    // A double u = 1- rounds to 1.0f when a caller narrows it: still finite
    Vec3 x = SampleAs<float>(w, {1, 1, 1, 1}, p);
    if (w.domain() != Domain::Square && w.domain() != Domain::Cube) CHECK(Finite(x));
  });
}

TEST_CASE("float and double samples agree", "[warps]") {
  double worst = 0;
  std::string worst_label;
  ForEachCase([&](const Warp& w, const WarpParams& p, const std::string& label) {
    if (w.domain() == Domain::Triangle && FarTriangle(p)) return;  // float spacing 0.06 at 1e6
    int failures = 0;
    for (int k = 0; k < 200; ++k) {
      // Quasi-random interior points, exactly representable in float
      std::array<double, 4> u;
      for (int i = 0; i < 4; ++i)
        u[i] = double(float(std::fmod((k + 0.5) * (0.7548776662 + 0.13 * i), 1.0)));
      Vec3 xd = SampleAs<double>(w, u, p), xf = SampleAs<float>(w, u, p);
      double e = glm::length(xf - xd) / (1 + glm::length(xd));
      if (e > worst)
        worst = e, worst_label = fmt::format("{} at u = {}", label, Str(u, w.dimension()));
      if (!(e <= 2e-5) && ++failures <= 3)
        FAIL_CHECK(fmt::format("{}: u = {} -> double {}, float {}", label, Str(u, w.dimension()),
                               Str(xd, 3), Str(xf, 3)));
    }
  });
  WARN(fmt::format("largest float/double difference {:.2g} ({})", worst, worst_label));
}

TEST_CASE("invert(sample(u)) returns u", "[warps]") {
  std::vector<double> grid;
  for (int k = 0; k < 15; ++k) grid.push_back((k + 0.43) / 15);
  ForEachCase([&](const Warp& w, const WarpParams& p, const std::string& label) {
    if (!w.invertible()) return;
    int d = w.dimension(), failures = 0;
    bool fast = w.name() == "gaussian_inverse_cdf_3d_fast";
    double tol_u = fast ? 1e-7 : 1e-9;
    auto report = [&](const char* what, const auto& u, const Vec3& x, const auto& ui) {
      if (++failures <= 3)
        FAIL_CHECK(fmt::format("{}: {}: u = {} -> x = {} -> u' = {}", label, what, Str(u, d),
                               Str(x, 3), Str(ui, d)));
    };
    auto run = [&](const std::array<double, 4>& u, bool at_extreme) {
      Vec3 x = SampleAs<double>(w, u, p);
      std::array<double, 4> ui = *w.invert(x, p);
      // The fold is two-to-one: its canonical preimage is the un-flipped one
      std::array<double, 4> expect = u;
      if (w.name() == "triangle_fold" && u[0] + u[1] > 1) expect = {1 - u[0], 1 - u[1], 0, 0};
      bool same_u = true;
      for (int i = 0; i < d; ++i) {
        double e = std::abs(ui[i] - expect[i]);  // angles wrap: u = 0 and u = 1- are neighbours
        same_u = same_u && std::min(e, std::abs(e - 1)) <= tol_u;
      }
      // At branch points (the disk's centre, a pole) u is ambiguous, but sample(u') is still x
      Vec3 xi = SampleAs<double>(w, ui, p);
      bool same_x = glm::length(xi - x) <= (fast ? 1e-6 : 1e-8) * (1 + glm::length(x));
      if (!same_u && !(at_extreme && same_x)) report(same_x ? "u' != u" : "x' != x", u, x, ui);
    };
    if (d == 2)
      for (const auto& u : Lattice(grid, 2)) run(u, false);
    if (d == 3)
      for (int k = 0; k < 400; ++k)
        run({grid[k % 15], grid[(k / 15) % 15], grid[(k * 7 + 3) % 15], 0}, false);
    for (const auto& u : Lattice({0, 0.5, 0.75, kOneMinusD}, d)) run(u, true);
  });
}

using GK = boost::math::quadrature::gauss_kronrod<double, 15>;

/// The integral of f over [b0, bn] split at the breakpoints, adaptive Gauss-Kronrod on each piece.
double Quad(const std::function<double(double)>& f, const std::vector<double>& breaks,
            unsigned depth = 3) {
  double sum = 0;
  for (size_t i = 0; i + 1 < breaks.size(); ++i)
    if (breaks[i + 1] > breaks[i]) sum += GK::integrate(f, breaks[i], breaks[i + 1], depth, 1e-11);
  return sum;
}

/// Breakpoints of [a, b] refined geometrically toward both ends, 2^-levels of the length.
std::vector<double> Graded(double a, double b, int levels) {
  std::vector<double> out{a};
  for (int k = levels; k >= 2; --k) out.push_back(a + (b - a) * std::ldexp(1.0, -k));
  for (int k = 1; k <= levels; ++k) out.push_back(b - (b - a) * std::ldexp(1.0, -k));
  out.push_back(b);
  return out;
}

double IntegratePdf(const Warp& w, const WarpParams& p) {
  auto pdf = [&](double x, double y, double z) { return w.pdf(Vec3(x, y, z), p); };
  std::vector<double> unit{-0.5, 0, 1, 1.5};
  std::vector<double> line{-10, -7.5, -5, -2.5, 0, 2.5, 5, 7.5, 10};
  switch (w.domain()) {
    case Domain::Square:
      return Quad([&](double x) { return Quad([&](double y) { return pdf(x, y, 0); }, unit); },
                  unit);
    case Domain::Cube:
      return Quad(
          [&](double x) {
            return Quad(
                [&](double y) { return Quad([&](double z) { return pdf(x, y, z); }, unit); }, unit);
          },
          unit);
    case Domain::Disk:
      return Quad(
          [&](double phi) {
            return Quad([&](double r) { return r * pdf(r * std::cos(phi), r * std::sin(phi), 0); },
                        {0, 1, 1.5});
          },
          {0, Pi<double> / 2, Pi<double>, 1.5 * Pi<double>, 2 * Pi<double>});
    case Domain::Hemisphere:
    case Domain::Sphere: {
      // Grade theta toward the poles down to the lobe's width (1e-4 rad for alpha = 1e-4), and
      // phi toward k pi/2, where anisotropic lobes sit. The visible-normal pdf has a kink along
      // wi . wm = 0 that misleads Gauss-Kronrod's error estimate in phi: adapt in theta only.
      double width = 1, ratio = 1;
      if (w.name().starts_with("ggx")) {
        width = std::min(S(p, "alpha_x"), S(p, "alpha_y"));
        ratio = std::max(S(p, "alpha_x"), S(p, "alpha_y")) / width;
      }
      if (w.name() == "henyey_greenstein") width = 1 - std::abs(S(p, "g"));
      if (w.name() == "von_mises_fisher") width = 1 / std::sqrt(std::max(S(p, "kappa"), 1.0));
      int levels = std::clamp(int(std::ceil(std::log2(Pi<double> / 2 / width))) + 4, 4, 24);
      std::vector<double> theta = Graded(0, Pi<double> / 2, levels);
      std::vector<double> lower =
          Graded(Pi<double> / 2, Pi<double>, w.domain() == Domain::Sphere ? levels : 1);
      theta.insert(theta.end(), lower.begin() + 1, lower.end());
      int phi_levels = ratio > 1.5 ? int(std::ceil(std::log2(ratio))) + 5 : 3;
      std::vector<double> phi;
      for (int q = 0; q < 4; ++q)
        for (double b : Graded(q * Pi<double> / 2, (q + 1) * Pi<double> / 2, phi_levels))
          if (phi.empty() || b > phi.back()) phi.push_back(b);
      return Quad(
          [&](double t) {
            double st = std::sin(t), ct = std::cos(t);
            return st * Quad([&](double f) { return pdf(st * std::cos(f), st * std::sin(f), ct); },
                             phi, 0);
          },
          theta, 2);
    }
    case Domain::Strip: {
      double s = w.name() == "rayleigh" ? 1 / std::sqrt(S(p, "rate")) : 1 / S(p, "rate");
      std::vector<double> y{-s, 0, s / 16, s / 4, s, 2 * s, 4 * s, 8 * s, 16 * s, 40 * s};
      return Quad([&](double x) { return Quad([&](double v) { return pdf(x, v, 0); }, y); }, unit);
    }
    case Domain::Plane:
      return Quad([&](double x) { return Quad([&](double y) { return pdf(x, y, 0); }, line); },
                  line);
    case Domain::Space: {
      std::vector<double> l{-9, -6, -3, 0, 3, 6, 9};
      return Quad(
          [&](double x) {
            return Quad(
                [&](double y) { return Quad([&](double z) { return pdf(x, y, z); }, l, 1); }, l, 1);
          },
          l, 1);
    }
    case Domain::Triangle: {
      // Over the triangle's plane in barycentric coordinates, dA = |n| db_q db_r
      TriangleGeometry t(p);
      double jac = glm::length(t.n);
      return Quad(
          [&](double b1) {
            return Quad(
                [&](double b2) {
                  Vec3 x = t.p + b1 * t.e1 + b2 * t.e2;
                  return jac * pdf(x.x, x.y, x.z);
                },
                {-0.25, 0, std::clamp(1 - b1, 0.0, 1.0), 1, 1.25});
          },
          {-0.25, 0, 1, 1.25});
    }
  }
  return 0;
}

TEST_CASE("every pdf integrates to 1 over its domain", "[warps]") {
  double worst = 0;
  ForEachCase([&](const Warp& w, const WarpParams& p, const std::string& label) {
    double integral = IntegratePdf(w, p);
    INFO(label << ": integral " << fmt::format("{:.12g}", integral));
    CHECK(std::abs(integral - 1) <= 1e-5);
    worst = std::max(worst, std::abs(integral - 1));
  });
  WARN(fmt::format("largest |integral - 1| over all warps and parameters: {:.2g}", worst));
}

/// |Jacobian| of u -> x in the domain's measure, by central differences.
double Jacobian(const Warp& w, const WarpParams& p, std::array<double, 4> u) {
  const double h = 1e-5;
  int d = w.dimension();
  std::array<Vec3, 3> col;
  for (int i = 0; i < d; ++i) {
    auto a = u, b = u;
    a[i] -= h, b[i] += h;
    col[i] = (SampleAs<double>(w, b, p) - SampleAs<double>(w, a, p)) / (2 * h);
  }
  if (d == 3) return std::abs(glm::determinant(glm::dmat3(col[0], col[1], col[2])));
  if (w.domain() == Domain::Hemisphere || w.domain() == Domain::Sphere ||
      w.domain() == Domain::Triangle)
    return glm::length(glm::cross(col[0], col[1]));
  return std::abs(col[0].x * col[1].y - col[0].y * col[1].x);
}

TEST_CASE("pdf(sample(u)) |det d sample / du| = 1: each pdf is the density of its map", "[warps]") {
  ForEachCase([&](const Warp& w, const WarpParams& p, const std::string& label) {
    if (w.dimension() == 4) return;  // gaussian_box_muller_3d drops a coordinate
    if (w.domain() == Domain::Triangle && FarTriangle(p)) return;  // differences lose 1e-4 at 1e6
    // The fold is two-to-one, so its density is twice the inverse Jacobian
    double preimages = w.name() == "triangle_fold" ? 2 : 1;
    int failures = 0;
    for (int i = 0; i < 11; ++i)
      for (int j = 0; j < 11; ++j) {
        std::array<double, 4> u{(i + 0.37) / 11, (j + 0.61) / 11, (i + j + 0.29) / 22, 0};
        Vec3 x = SampleAs<double>(w, u, p);
        double pdf =
            w.expected_to_fail_check() ? TriangleBarycentricNaiveTruePdf(x, p) : w.pdf(x, p);
        double product = pdf * Jacobian(w, p, u) / preimages;
        if (!(std::abs(product - 1) <= 1e-4) && ++failures <= 3)
          FAIL_CHECK(fmt::format("{}: u = {} -> x = {}: pdf * |J| = {}", label,
                                 Str(u, w.dimension()), Str(x, 3), product));
      }
  });
}

TEST_CASE("ggx phi is branch-free: u1 = 0.25 and 0.75 land at pi/2 and 3 pi/2", "[warps]") {
  // The seed's form, atan((ay/ax) tan(2 pi u)) + {0, pi, 2 pi}, for comparison
  auto seed_phi = [](auto u, auto ax, auto ay) {
    using T = decltype(u);
    T offset = u <= T(0.25) ? 0 : u < T(0.75) ? Pi<T> : 2 * Pi<T>;
    return std::atan(ay / ax * std::tan(2 * Pi<T> * u)) + offset;
  };
  for (auto [ax, ay] :
       std::vector<std::pair<double, double>>{{0.3, 0.1}, {0.5, 0.5}, {1, 1e-4}, {1e-4, 1}}) {
    TrowbridgeReitz<double> d{ax, ay};
    TrowbridgeReitz<float> f{float(ax), float(ay)};
    INFO("alpha " << ax << ", " << ay);
    CHECK(std::abs(d.SamplePhi(0.25) - Pi<double> / 2) <= 1e-12);
    CHECK(std::abs(d.SamplePhi(0.75) - 1.5 * Pi<double>) <= 1e-12);
    CHECK(std::abs(f.SamplePhi(0.25f) - Pi<float> / 2) <= 1e-6f);
    CHECK(std::abs(f.SamplePhi(0.75f) - 1.5f * Pi<float>) <= 1e-6f);
    Vec3 w = d.SampleWm({0.75, 0.5});
    CHECK(std::abs(SphericalPhi(w) - 1.5 * Pi<double>) <= 1e-12);
    // The seed's form lands half a turn away: at 5 pi/2 in double, at -pi/2 in float
    CHECK(std::abs(seed_phi(0.75, ax, ay) - 1.5 * Pi<double>) > 3);
    CHECK(std::abs(seed_phi(0.25f, float(ax), float(ay)) - Pi<float> / 2) > 3);
  }
}

TEST_CASE("ggx float samples keep the lobe near the pole at alpha 1e-4", "[warps]") {
  for (float a : {1e-4f, 1e-3f}) {
    TrowbridgeReitz<float> f{a, a};
    TrowbridgeReitz<double> d{a, a};
    for (float u2 : {1e-6f, 0.01f, 0.3f, 0.5f, 0.9f}) {
      Vec3 wf(f.SampleWm({0.1f, u2})), wd = d.SampleWm({0.1, u2});
      double sf = std::hypot(wf.x, wf.y), sd = std::hypot(wd.x, wd.y);
      INFO("alpha " << a << " u2 " << u2 << ": sin theta float " << sf << " double " << sd);
      CHECK(sf > 0);
      CHECK(std::abs(sf - sd) <= 1e-5 * sd);
      float cos_theta = float(wf.z);  // what sqrt(1 - cos^2) would have given in float
      if (u2 <= 0.5f && a == 1e-4f) CHECK(std::sqrt(1 - cos_theta * cos_theta) == 0.0f);
    }
  }
}

// Reference quantiles Phi^-1(p) of the exact double p, from Boost.Math with cpp_bin_float_50
// (50 digits), each checked by evaluating erfc back to p within 1e-47 relative.
const std::vector<std::pair<double, double>> kQuantiles = {
    {4.9406564584124654e-324, -3.846740561714434625078e+01},
    {9.9998886718268301e-321, -3.826912534303265101818e+01},
    {2.2250738585072014e-308, -3.751937934714449982068e+01},
    {1e-300, -3.704709629936119923655e+01},
    {1.0000000000000001e-250, -3.379958617269483746959e+01},
    {9.9999999999999998e-201, -3.020559417957964306312e+01},
    {1e-150, -2.612296119059398350925e+01},
    {1e-100, -2.127345356096532429418e+01},
    {1e-50, -1.493333753478848898066e+01},
    {8.6736173798840355e-19, -8.773321169027551681854e+00},  // 2^-60
    {1.1102230246251565e-16, -8.209536151601386855631e+00},  // 2^-53
    {1.3888000000000001e-11, -6.657904049264249634053e+00},  // r = 5, the far-tail split
    {1.3888999999999999e-11, -6.657893463812073923717e+00},
    {1e-10, -6.361340902404056199100e+00},
    {1e-08, -5.612001244174788727930e+00},
    {9.9999999999999995e-07, -4.753424308822898957339e+00},
    {0.001, -3.090232306167813535358e+00},
    {0.025000000000000001, -1.959963984540054211780e+00},
    {0.074999990000000002, -1.439531541582168032716e+00},  // |p - 1/2| = 0.425, the central split
    {0.075000010000000006, -1.439531400294750923176e+00},
    {0.20000000000000001, -8.416212335729141655225e-01},
    {0.40000000000000002, -2.533471031357997413247e-01},
    {0.49999900000000003, -2.506628274566559377905e-06},
    {0.5, 0.0},
    {0.50000009999999995, 2.506628273311648301162e-07},
    {0.69999999999999996, 5.244005127080406563136e-01},
    {0.92500000000000004, 1.439531470938456229063e+00},
    {0.97499999999999998, 1.959963984540053855604e+00},
    {0.99999899999999997, 4.753424308817087765688e+00},
    {0.99999999989999999, 6.361340889697421864155e+00},
    {0.99999999999909051, 7.047700256664408725351e+00},  // 1 - 2^-40
    {0.99999999999999989, 8.209536151601386855631e+00},  // 1 - 2^-53
};

double RelativeError(double x, double ref) {
  return ref == 0 ? std::abs(x) : std::abs(x - ref) / std::abs(ref);
}

TEST_CASE("inverse normal CDF against 50-digit reference quantiles", "[warps]") {
  double worst = 0, worst_fast = 0;
  for (auto [p, ref] : kQuantiles) {
    INFO(fmt::format("p = {:.17g}: ppnd16 {:.17g}, ppnd7 {:.17g}, reference {:.17g}", p,
                     InverseNormalCdf(p), InverseNormalCdfFast(p), ref));
    worst = std::max(worst, RelativeError(InverseNormalCdf(p), ref));
    worst_fast = std::max(worst_fast, RelativeError(InverseNormalCdfFast(p), ref));
    CHECK(RelativeError(InverseNormalCdf(p), ref) <= 2e-15);
    CHECK(RelativeError(InverseNormalCdfFast(p), ref) <= 1.5e-7);
  }
  WARN(fmt::format("table max relative error: PPND16 {:.2g}, PPND7 {:.2g}", worst, worst_fast));
  // u = 0 and 1 clamp to the nearest representable probability; NaN stays NaN
  CHECK(InverseNormalCdf(0.0) == InverseNormalCdf(4.9406564584124654e-324));
  CHECK(InverseNormalCdf(1.0) == -InverseNormalCdf(0.0));
  CHECK(std::isnan(InverseNormalCdf(std::nan(""))));
  CHECK(std::abs(InverseNormalCdfFast(0.0f) + 14.1214f) < 1e-3f);
}

TEST_CASE("inverse normal CDF on a dense sweep of (0, 1) against Boost long double", "[warps]") {
  auto ref = [](double p) -> long double {
    if (p < 0.5) return -std::sqrt(2.0L) * boost::math::erfc_inv(2.0L * p);
    return std::sqrt(2.0L) * boost::math::erfc_inv(2.0L * (1.0L - (long double)p));
  };
  double worst = 0, worst_fast = 0, worst_float = 0;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    // Log-spaced from the smallest positive double to 1/2, mirrored, and uniform in the middle
    double t = double(i) / n,
           lo = std::exp(std::log(4.9406564584124654e-324) * (1 - t) + std::log(0.5) * t);
    for (double p : {lo, 1 - lo, t}) {
      if (!(p > 0 && p < 1) || p == 0.5) continue;
      long double r = ref(p);
      worst = std::max(worst, double(std::abs((InverseNormalCdf(p) - r) / r)));
      worst_fast = std::max(worst_fast, double(std::abs((InverseNormalCdfFast(p) - r) / r)));
      float pf = float(p);
      if (pf > 0 && pf < 1 && pf != 0.5f)
        worst_float =
            std::max(worst_float, double(std::abs((InverseNormalCdfFast(pf) - ref(pf)) / ref(pf))));
    }
  }
  WARN(fmt::format("sweep max relative error: PPND16 {:.2g}, PPND7 {:.2g}, PPND7 in float {:.2g}",
                   worst, worst_fast, worst_float));
  CHECK(worst <= 2e-15);
  CHECK(worst_fast <= 1.5e-7);
  CHECK(worst_float <= 5e-7);
}

TEST_CASE("triangle barycentrics are non-negative by construction", "[warps]") {
  std::vector<double> vals{0,           1e-17, 0.25,       0.5 - 1e-17, 0.5,
                           0.5 + 1e-16, 0.75,  kOneMinusF, kOneMinusD};
  for (int k = 1; k < 40; ++k) vals.push_back(k / 40.0);
  auto check = [](auto b, const auto& u) {
    INFO(fmt::format("u = ({:.17g}, {:.17g}) -> b = ({:.17g}, {:.17g}, {:.17g})", double(u.x),
                     double(u.y), double(b.x), double(b.y), double(b.z)));
    CHECK((b.x >= 0 && b.y >= 0 && b.z >= 0));
    CHECK(std::abs(double(b.x) + double(b.y) + double(b.z) - 1) <=
          4 * std::numeric_limits<decltype(b.x)>::epsilon());
  };
  for (double a : vals)
    for (double c : vals) {
      Vec2 u(a, c);
      Vec2f uf(u);
      if (uf.x >= 1 || uf.y >= 1) uf = glm::min(uf, Vec2f(kOneMinusF));
      check(SampleTriangleFold(u), u), check(SampleTriangleFold(uf), uf);
      check(SampleTriangleBarycentricNaive(u), u), check(SampleTriangleBarycentricNaive(uf), uf);
      check(SampleTriangleBarycentricSqrt(u), u), check(SampleTriangleBarycentricSqrt(uf), uf);
      check(SampleTriangleLowDistortion(u), u), check(SampleTriangleLowDistortion(uf), uf);
    }
}

TEST_CASE("triangles offset by 1e6 keep their samples inside", "[warps]") {
  WarpParams p = FindWarp("triangle_fold")->defaults();
  V(p, "p") = {1e6 - 1, 1e6 - 0.8, -1e6}, V(p, "q") = {1e6 + 1, 1e6 - 0.8, -1e6},
       V(p, "r") = {1e6 - 0.2, 1e6 + 0.9, -1e6 + 0.5};
  for (const char* name : {"triangle_fold", "triangle_barycentric_naive",
                           "triangle_barycentric_sqrt", "triangle_low_distortion"}) {
    const Warp& w = *FindWarp(name);
    for (const auto& u : Lattice({0, 1e-9, 0.1, 0.3, 0.5, 0.7, 0.9, 1 - 1e-9, kOneMinusD}, 2)) {
      Vec3 b = TriangleCoords(p, SampleAs<double>(w, u, p));
      INFO(fmt::format("{}: u = {} -> b = {}", name, Str(u, 2), Str(b, 3)));
      CHECK((b.x >= -1e-9 && b.y >= -1e-9 && b.x + b.y <= 1 + 1e-9 && std::abs(b.z) <= 1e-9));
    }
  }
}

TEST_CASE("degenerate triangles are rejected with a clear message", "[warps]") {
  const Warp& w = *FindWarp("triangle_low_distortion");
  auto message = [&](Vec3 a, Vec3 b, Vec3 c) {
    WarpParams p = w.defaults();
    V(p, "p") = a, V(p, "q") = b, V(p, "r") = c;
    return w.validate(p);
  };
  for (std::string m :
       {message({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), message({1, 2, 3}, {1, 2, 3}, {0, 1, 0}),
        message({5, 5, 5}, {5, 5, 5}, {5, 5, 5}), message({0, 0, 0}, {1, 0, 0}, {0.5, 1e-9, 0}),
        message({1e6, 0, 0}, {1e6 + 1, 0, 0}, {1e6 + 2, 0, 0})}) {
    INFO(m);
    CHECK(m.find("degenerate") != std::string::npos);
  }
  CHECK(message({0, 0, 0}, {1, 0, 0}, {0.5, 1e-3, 0}) == "");
  CHECK(message({1e6, 1e6, 1e6}, {1e6 + 1, 1e6, 1e6}, {1e6, 1e6 + 1, 1e6}) == "");
  WarpParams nan = w.defaults();
  V(nan, "q").x = std::nan("");
  CHECK(w.validate(nan) != "");
}

TEST_CASE("the naive barycentric map is not uniform, the others are", "[warps]") {
  const WarpParams p = FindWarp("triangle_fold")->defaults();
  for (const Warp* w : AllWarps()) {
    if (w->domain() != Domain::Triangle) continue;
    // Mean weight of p over a fine jittered grid: 1/3 for a uniform map, E[u1] = 1/2 for the naive
    double sum = 0;
    const int n = 200;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Vec3 b = TriangleCoords(p, SampleAs<double>(*w, {(i + 0.5) / n, (j + 0.5) / n, 0, 0}, p));
        sum += 1 - b.x - b.y;
      }
    double mean = sum / (n * n);
    INFO(w->name() << ": mean b_p " << mean);
    if (w->expected_to_fail_check())
      CHECK(std::abs(mean - 0.5) < 1e-3);
    else
      CHECK(std::abs(mean - 1.0 / 3) < 1e-3);
  }
}

TEST_CASE("phase lobes point along +z: mean cosine g (Henyey-Greenstein), coth k - 1/k (vMF)",
          "[warps]") {
  // cos(theta) depends on u1 only, so the mean is a 1D midpoint integral over u1
  auto mean_cos = [](const Warp& w, const WarpParams& p) {
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += SampleAs<double>(w, {(i + 0.5) / n, 0.3, 0, 0}, p).z;
    return sum / n;
  };
  for (double g : {-0.999, -0.9, -0.3, 0.0, 1e-9, 0.3, 0.9, 0.999}) {
    WarpParams p = FindWarp("henyey_greenstein")->defaults();
    S(p, "g") = g;
    INFO("g = " << g);
    CHECK(std::abs(mean_cos(*FindWarp("henyey_greenstein"), p) - g) < 1e-6);
  }
  for (double k : {1e-8, 0.5, 5.0, 1e4}) {
    WarpParams p = FindWarp("von_mises_fisher")->defaults();
    S(p, "kappa") = k;
    double expect = k < 1e-4 ? k / 3 : 1 / std::tanh(k) - 1 / k;
    INFO("kappa = " << k);
    CHECK(std::abs(mean_cos(*FindWarp("von_mises_fisher"), p) - expect) < 1e-6);
  }
}

TEST_CASE("sampling many points at once gives each point's sample, bit for bit", "[warps]") {
  // Every built-in warp through sample_each, and GGX's kept azimuths again with other roughness,
  // other uniforms at the same places, and u1 = -0 where it was 0
  std::vector<double> u;
  for (int i = 0; i < 500; ++i)
    for (int d = 0; d < 4; ++d) u.push_back(std::fmod(0.1234567 * (i + 1) * (d + 3), 1.0));
  u[0] = 0, u[4] = 0.25, u[8] = 0.75;  // the quarter turns SinCos2Pi makes exact
  const auto same = [&](const Warp& w, const WarpParams& p) {
    std::vector<Vec3> out(u.size() / 4);
    w.sample_each(u.data(), 4, int(out.size()), p, out.data());
    int differ = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const Vec3 one = w.sample(std::span<const double>(&u[4 * i], 4), p);
      for (int k = 0; k < 3; ++k)
        differ += std::bit_cast<std::uint64_t>(one[k]) != std::bit_cast<std::uint64_t>(out[i][k]);
    }
    return differ;
  };
  for (const Warp* w : AllWarps()) {
    INFO(w->name());
    CHECK(same(*w, w->defaults()) == 0);
  }
  const Warp& ggx = *FindWarp("ggx_ndf");
  WarpParams p = ggx.defaults();
  for (auto [ax, ay] : {std::pair{0.05, 0.8}, {0.3, 0.3}, {1.0, 0.01}}) {
    S(p, "alpha_x") = ax, S(p, "alpha_y") = ay;
    CHECK(same(ggx, p) == 0);
  }
  u[0] = -0.0;
  for (std::size_t i = 4; i < u.size(); i += 8) u[i] = 1 - u[i];
  CHECK(same(ggx, p) == 0);
}

}  // namespace
}  // namespace warpreel
