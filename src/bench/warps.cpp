// Bench section 1: every warp's cost per sample in float and double and of its derived density
// (dual numbers), and its largest error against a higher-precision reference over a dense grid
// of u that includes 0, 1- and the branch points.
#include <fmt/format.h>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "bench/bench.h"
#include "math/rng.h"
#include "warps/disk.h"
#include "warps/gaussian.h"
#include "warps/hemisphere.h"
#include "warps/microfacet.h"
#include "warps/normal_cdf.h"
#include "warps/phase.h"
#include "warps/square.h"
#include "warps/triangle.h"
#include "warps/warp.h"

namespace warpreel::bench {
namespace {

using Real = long double;
using Reference = Vec3T<Real> (*)(const Real* u, const WarpParams& params);

// Keeps timed results alive so the optimiser cannot drop the work being timed.
volatile double g_sink = 0;

template <typename W>
Vec3T<Real> SampleInLongDouble(const Real* u, const WarpParams& params) {
  return W::template Sample<Real>(u, params);
}

/// Phi^-1 to long double precision (Boost.Math), from the nearer end so 1- keeps its digits.
Real ReferenceQuantile(Real u) {
  static const boost::math::normal_distribution<Real> normal;
  return u <= 0.5L ? boost::math::quantile(normal, u) : -boost::math::quantile(normal, 1 - u);
}

/// The per-axis inverse CDF warps call double-only or float-only code, so their long double
/// reference is Boost's quantile with the warps' own floor on u.
Vec3T<Real> GaussianInverseCdfReference(const Real* u, const WarpParams&) {
  auto axis = [](Real v) {
    return ReferenceQuantile(std::max(v, Real(std::numeric_limits<float>::min())));
  };
  return {axis(u[0]), axis(u[1]), axis(u[2])};
}

struct ReferenceEntry {
  std::string_view name;
  Reference reference;
};

template <typename... W>
std::vector<ReferenceEntry> Entries() {
  return {{W::kName, &SampleInLongDouble<W>}...};
}

/// The long double reference of a warp, or nullptr for a warp not listed here (then the
/// double version is its reference).
Reference ReferenceOf(std::string_view name) {
  static const std::vector<ReferenceEntry> kEntries = [] {
    auto v = Entries<Square, Cube, UniformDiskPolar, UniformDiskConcentric, UniformHemisphere,
                     CosineHemisphere, UniformSphere, Exponential, Rayleigh, BoxMuller,
                     GaussianBoxMuller3D, TriangleFold, TriangleBarycentricNaive,
                     TriangleBarycentricSqrt, TriangleLowDistortion, GgxNdf, GgxVndf,
                     HenyeyGreenstein, VonMisesFisher>();
    v.push_back({GaussianInverseCdf3D::kName, &GaussianInverseCdfReference});
    v.push_back({GaussianInverseCdf3DFast::kName, &GaussianInverseCdfReference});
    return v;
  }();
  for (const ReferenceEntry& e : kEntries)
    if (e.name == name) return e.reference;
  return nullptr;
}

/// Values of one uniform for the error grid, in T: a regular grid of `n` steps, 0, 1-, the
/// smallest normal number, and both neighbours of the branch points 1/4, 1/2, 3/4.
template <typename T>
std::vector<T> GridValues(int n) {
  const T eps = std::numeric_limits<T>::epsilon();
  std::vector<T> v = {T(0),       std::numeric_limits<T>::min(),
                      T(1e-30),   eps,
                      T(1e-4),    OneMinusEpsilon<T>,
                      T(1) - eps, T(1) - T(1e-4)};
  for (T b : {T(0.25), T(0.5), T(0.75)})
    v.insert(v.end(), {b, std::nextafter(b, T(0)), std::nextafter(b, T(1))});
  for (int k = 1; k < n; ++k) v.push_back(T(k) / T(n));
  for (T& x : v) x = std::min(x, OneMinusEpsilon<T>);
  return v;
}

struct ErrorResult {
  double max_error = 0;  ///< max over coordinates of |x - ref| / max(1, |ref|)
  std::array<double, 4> worst_u{};
  bool finite = true;
};

/// The largest error of the T version of warp over the tensor grid of GridValues.
template <typename T>
ErrorResult MaxError(const Warp& warp, const WarpParams& params, Reference reference, int n) {
  const int d = warp.dimension();
  const std::vector<T> values = GridValues<T>(n);
  const std::size_t m = values.size();
  std::size_t total = 1;
  for (int k = 0; k < d; ++k) total *= m;
  ErrorResult r;
  for (std::size_t index = 0; index < total; ++index) {
    T u[4] = {0, 0, 0, 0};
    Real ur[4] = {0, 0, 0, 0};
    double ud[4] = {0, 0, 0, 0};
    for (std::size_t k = 0, rest = index; k < std::size_t(d); ++k, rest /= m)
      u[k] = values[rest % m], ur[k] = u[k], ud[k] = double(u[k]);
    Vec3T<T> x = warp.sample(std::span<const T>(u, 4), params);
    Vec3T<Real> ref = reference ? reference(ur, params)
                                : Vec3T<Real>(warp.sample(std::span<const double>(ud, 4), params));
    double error = 0;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(double(x[k]))) r.finite = false;
      const Real diff = std::abs(Real(x[k]) - ref[k]) / std::max(Real(1), std::abs(ref[k]));
      error =
          std::max(error, std::isfinite(double(x[k])) ? double(diff)
                                                      : std::numeric_limits<double>::infinity());
    }
    if (error > r.max_error) {
      r.max_error = error;
      for (int k = 0; k < 4; ++k) r.worst_u[k] = ud[k];
    }
  }
  return r;
}

/// Nanoseconds per call of sample(u) through the Warp interface, as the renderer calls it.
template <typename T>
double NsPerSample(const Warp& warp, const WarpParams& params, const std::vector<T>& u,
                   int repeats) {
  const std::size_t n = u.size() / 4;
  double best = BestOf(repeats, [&] {
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Vec3T<T> x = warp.sample(std::span<const T>(&u[4 * i], 4), params);
      sum += double(x.x) + double(x.y) + double(x.z);
    }
    g_sink = g_sink + sum;
  });
  return best / double(n) * 1e9;
}

/// Nanoseconds per derived density 1 / |J(u)|, J from the warp's exact derivatives (dual
/// numbers), over the first `count` u; nothing for a warp without a square Jacobian.
std::optional<double> NsPerDerivedDensity(const Warp& warp, const WarpParams& params,
                                          const std::vector<double>& u, int count, int repeats) {
  if (!warp.derivatives(std::span<const double>(&u[0], 4), params)) return std::nullopt;
  double best = BestOf(repeats, [&] {
    double sum = 0;
    for (int i = 0; i < count; ++i) {
      std::span<const double> ui(&u[4 * std::size_t(i)], 4);
      sum += 1 / JacobianDeterminant(warp.domain(), *warp.derivatives(ui, params));
    }
    g_sink = g_sink + sum;
  });
  return best / double(count) * 1e9;
}

std::string DescribeU(const std::array<double, 4>& u, int d) {
  std::string s = "(";
  for (int k = 0; k < d; ++k) {
    double x = u[k];
    // 1- shows as such: "1-2^-24" reads better than 0.99999994
    if (x > 0.999)
      s += fmt::format("{}1-{:.2g}", k ? "," : "", 1 - x);
    else
      s += fmt::format("{}{:.3g}", k ? "," : "", x);
  }
  return s + ")";
}

Cell ErrorCell(const ErrorResult& r) {
  return r.finite ? Number(r.max_error, "{:.2g}")
                  : Cell{"non-finite", std::numeric_limits<double>::infinity()};
}

/// Rows for the inverse normal CDF on its own: the exact and the fast variant.
void AddQuantileRows(Table& table, int samples, int repeats, int grid) {
  Pcg32 rng(7);
  std::vector<double> ud(samples);
  for (double& x : ud) x = rng.NextDouble();
  std::vector<float> uf(ud.begin(), ud.end());
  auto time = [&](auto f, const auto& u) {
    double best = BestOf(repeats, [&] {
      double sum = 0;
      for (auto x : u) sum += double(f(x));
      g_sink = g_sink + sum;
    });
    return best / double(u.size()) * 1e9;
  };
  auto error = [&](auto f, auto zero) {
    using T = decltype(zero);
    double worst = 0, at = 0;
    for (T u : GridValues<T>(grid * 64)) {
      const T clamped = std::max(u, T(std::numeric_limits<float>::min()));
      const Real ref = ReferenceQuantile(Real(clamped));
      const double e = double(std::abs(Real(f(clamped)) - ref) / std::max(Real(1), std::abs(ref)));
      if (e > worst) worst = e, at = double(u);
    }
    return std::pair{worst, at};
  };
  auto exact = [](double u) { return InverseNormalCdf(u); };
  auto fast_d = [](double u) { return InverseNormalCdfFast(u); };
  auto fast_f = [](float u) { return InverseNormalCdfFast(u); };
  auto [e16, at16] = error(exact, 0.0);
  table.rows.push_back({Label("Φ⁻¹ AS241 PPND16"), Label("function"), None(),
                        Number(time(exact, ud), "{:.1f}"), None(), None(), Number(e16, "{:.2g}"),
                        Label(DescribeU({at16}, 1)), Label("Boost long double")});
  auto [ef, atf] = error(fast_f, 0.0f);
  auto [ed, atd] = error(fast_d, 0.0);
  table.rows.push_back({Label("Φ⁻¹ AS241 PPND7 (fast)"), Label("function"),
                        Number(time(fast_f, uf), "{:.1f}"), Number(time(fast_d, ud), "{:.1f}"),
                        None(), Number(ef, "{:.2g}"), Number(ed, "{:.2g}"),
                        Label(DescribeU({atf}, 1)), Label("Boost long double")});
}

}  // namespace

Table WarpTable(const Context& context) {
  const int samples = context.quick ? 1 << 16 : 1 << 19;
  const int repeats = context.quick ? 3 : 5;
  Table table;
  table.id = "warps";
  table.title =
      "1. Warps: cost per sample and largest error (grid of u with 0, 1-, 1/4, 1/2, 3/4 and "
      "neighbours)";
  table.columns = {"warp",          "domain",         "ns float",        "ns double", "ns density",
                   "max err float", "max err double", "worst u (float)", "reference"};
  // The derived density's budget (issue 18): 10k points in at most 2 ms on one thread
  constexpr int kDensityPoints = 10000;
  double slowest_density = 0;
  std::string slowest_warp;

  // The same random u for every warp, in both precisions
  Pcg32 rng(1);
  std::vector<double> ud(std::size_t(samples) * 4);
  for (double& x : ud) x = rng.NextDouble();
  std::vector<float> uf(ud.size());
  for (std::size_t i = 0; i < ud.size(); ++i)
    uf[i] = std::min(float(ud[i]), OneMinusEpsilon<float>);

  for (const Warp* warp : AllWarps()) {
    const WarpParams params = warp->defaults();
    const Reference reference = ReferenceOf(warp->name());
    // Denser grids where there are fewer dimensions to cross: about 10^4..10^5 points each
    const int d = warp->dimension();
    const int n = (d == 2 ? 128 : d == 3 ? 24 : 8) / (context.quick ? 2 : 1);
    ErrorResult ef = MaxError<float>(*warp, params, reference, n);
    ErrorResult ed = MaxError<double>(*warp, params, reference, n);
    const std::optional<double> density =
        NsPerDerivedDensity(*warp, params, ud, kDensityPoints, repeats);
    if (density && *density > slowest_density)
      slowest_density = *density, slowest_warp = warp->name();
    table.rows.push_back(
        {Label(std::string(warp->name())), Label(std::string(DomainName(warp->domain()))),
         Number(NsPerSample(*warp, params, uf, repeats), "{:.1f}"),
         Number(NsPerSample(*warp, params, ud, repeats), "{:.1f}"),
         density ? Number(*density, "{:.1f}") : None(), ErrorCell(ef), ErrorCell(ed),
         Label(DescribeU(ef.worst_u, d)), Label(reference ? "long double" : "double")});
  }
  AddQuantileRows(table, samples, repeats, context.quick ? 64 : 256);
  table.notes = {
      fmt::format("ns: best of {} passes over {} random u through the Warp interface (a virtual "
                  "call, as the "
                  "renderer pays); default parameters.",
                  repeats, samples),
      "error: max over the grid and the coordinates of |x - x_ref| / max(1, |x_ref|), absolute on "
      "bounded domains "
      "and relative for large values; x_ref is the same warp in long double at the same u.",
      fmt::format("ns density: the density derived from the map, 1 / |J(u)| with J from the "
                  "warp's exact derivatives (dual numbers), best of {} passes over {} random u; "
                  "— for a warp of 4 uniforms. Slowest: {}, {:.2f} ms for {} points (target: "
                  "2 ms on one thread).",
                  repeats, kDensityPoints, slowest_warp, slowest_density * kDensityPoints * 1e-6,
                  kDensityPoints),
      "A large float error at a branch point means float rounding picked the other branch (e.g. "
      "the fold of "
      "triangle_fold at u1 + u2 = 1), not an inaccurate formula."};
  return table;
}

}  // namespace warpreel::bench
