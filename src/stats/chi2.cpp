#include "stats/chi2.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <fmt/format.h>
#include <boost/math/special_functions/gamma.hpp>

namespace warpreel {
namespace {

/// |w| may differ from 1 by this much on spheres (the bound for every warp).
constexpr double kUnitTolerance = 1e-6;

/// Uniforms in [0, 1) with 53 random bits. mt19937_64's output sequence is fixed by the standard,
/// so a seed gives the same samples on every platform (generate_canonical's is not).
class UniformStream {
 public:
  explicit UniformStream(std::uint64_t seed) : engine_(seed) {}
  double Next() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }

 private:
  std::mt19937_64 engine_;
};

std::string FormatVec(const Vec3& v, int dims) {
  return dims == 3 ? fmt::format("({:.9g}, {:.9g}, {:.9g})", v.x, v.y, v.z)
                   : fmt::format("({:.9g}, {:.9g})", v.x, v.y);
}

std::string FormatU(const std::array<double, 4>& u, int dimension) {
  std::string out = "u = (";
  for (int k = 0; k < dimension; ++k) out += fmt::format("{}{:.17g}", k ? ", " : "", u[k]);
  return out + ")";
}

/// Why a sample is not a point of the warp's domain, or "" when it is.
std::string CheckSample(const Warp& warp, const Histogram& h, const Vec3& x) {
  if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
    return fmt::format("non-finite sample ({}, {}, {})", x.x, x.y, x.z);
  switch (warp.domain()) {
    case Domain::Hemisphere:
    case Domain::Sphere:
      if (std::abs(glm::length(x) - 1) > kUnitTolerance)
        return fmt::format("sample {} is not a unit vector (|w| - 1 = {:.3g})", FormatVec(x, 3),
                           glm::length(x) - 1);
      break;
    case Domain::Triangle: {
      double scale = std::max({1.0, glm::length(h.map.origin), h.map.axes[0].hi});
      double off_plane = h.map.ToAxes(x).z;
      if (std::abs(off_plane) > 1e-9 * scale)
        return fmt::format("sample {} is {:.3g} off the triangle's plane", FormatVec(x, 3),
                           off_plane);
      break;
    }
    case Domain::Cube:
    case Domain::Space:
      break;
    default:
      if (x.z != 0) return fmt::format("planar sample {} has z = {}", FormatVec(x, 2), x.z);
  }
  return {};
}

ChiSquareResult Fail(ChiSquareResult result, std::string reason) {
  result.passed = false;
  result.reason = std::move(reason);
  return result;
}

}  // namespace

PooledStatistic PoolCells(std::span<const double> observed, std::span<const double> expected,
                          double min_expected) {
  std::vector<int> order(expected.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return expected[a] < expected[b]; });
  PooledStatistic out;
  double pool_expected = 0, pool_observed = 0, worst = -1;
  for (int cell : order) {
    double e = expected[cell], o = observed[cell];
    out.observed_total += o;
    if (e == 0) {
      if (o > 0 && out.zero_cell < 0) out.zero_cell = cell;
      continue;
    }
    out.expected_total += e;
    if (e < min_expected || (pool_expected > 0 && pool_expected < min_expected)) {
      // Below the threshold, or the pool still is: Mitsuba tops the pool up with the next cells
      pool_expected += e;
      pool_observed += o;
      continue;
    }
    double term = (o - e) * (o - e) / e;
    out.statistic += term;
    ++out.bins;
    if (term > worst) worst = term, out.worst_cell = cell;
  }
  if (pool_expected > 0) {
    out.statistic +=
        (pool_observed - pool_expected) * (pool_observed - pool_expected) / pool_expected;
    ++out.bins;
  }
  if (out.zero_cell >= 0) out.statistic = std::numeric_limits<double>::infinity();
  out.dof = out.bins - 1;
  return out;
}

double ChiSquarePValue(double statistic, int dof) {
  if (statistic == std::numeric_limits<double>::infinity()) return 0;  // a sample where none can be
  if (dof < 1 || std::isnan(statistic) || statistic < 0) return ChiSquareResult::kNaN;
  return boost::math::gamma_q(0.5 * dof, 0.5 * statistic);
}

double SidakSignificance(double alpha, int tests) {
  // 1 - (1 - alpha)^(1/n), written with log1p/expm1 so that it stays exact for tiny alpha
  return -std::expm1(std::log1p(-alpha) / std::max(tests, 1));
}

std::string DescribeParams(const Warp& warp, const WarpParams& params) {
  std::string out;
  for (const ParamSpec& spec : warp.params()) {
    if (!out.empty()) out += ' ';
    if (spec.vector) {
      const Vec3* v = params.Vector(spec.name);
      out += v ? fmt::format("{}=({:.3g},{:.3g},{:.3g})", spec.name, v->x, v->y, v->z)
               : fmt::format("{}=?", spec.name);
    } else {
      const double* x = params.Scalar(spec.name);
      out += x ? fmt::format("{}={:g}", spec.name, *x) : fmt::format("{}=?", spec.name);
    }
  }
  return out;
}

ChiSquareResult ChiSquareTest(const Warp& warp, const WarpParams& params,
                              const ChiSquareOptions& options, Histogram* histogram) {
  ChiSquareResult result;
  result.warp = std::string(warp.name());
  result.params = DescribeParams(warp, params);
  result.samples = options.samples;
  result.significance = options.significance;
  if (std::string invalid = warp.validate(params); !invalid.empty())
    return Fail(result, "invalid parameters: " + invalid);

  Histogram local;
  Histogram& h = histogram ? *histogram : local;
  h = ExpectedHistogram(warp, params, options.resolution, double(options.samples));
  for (int cell = 0; cell < h.size(); ++cell)
    if (!std::isfinite(h.expected[cell]) || h.expected[cell] < 0)
      return Fail(result, fmt::format("the pdf integrates to {} over {}", h.expected[cell],
                                      h.DescribeCell(cell)));

  UniformStream stream(options.seed);
  std::array<double, 4> u{};
  const int dimension = std::min(warp.dimension(), 4);
  for (std::uint64_t n = 0; n < options.samples; ++n) {
    for (int k = 0; k < dimension; ++k) u[k] = stream.Next();
    Vec3 x = warp.sample(std::span<const double>(u.data(), dimension), params);
    if (std::string bad = CheckSample(warp, h, x); !bad.empty())
      return Fail(result, fmt::format("{} at {}", bad, FormatU(u, dimension)));
    int cell = h.CellOf(x);
    if (cell < 0)
      return Fail(result,
                  fmt::format("sample {} at {} lies outside the grid (s = {})", FormatVec(x, 3),
                              FormatU(u, dimension), FormatVec(h.map.ToGrid(x), h.map.dims)));
    if (h.expected[cell] == 0)
      return Fail(result,
                  fmt::format("sample {} at {} lies in {}, where the pdf integrates to 0",
                              FormatVec(x, 3), FormatU(u, dimension), h.DescribeCell(cell)));
    if (double pdf = warp.pdf(x, params); !std::isfinite(pdf) || pdf <= 0)
      return Fail(result, fmt::format("sample {} at {} has pdf {}", FormatVec(x, 3),
                                      FormatU(u, dimension), pdf));
    h.observed[cell] += 1;
  }

  PooledStatistic pooled = PoolCells(h.observed, h.expected, options.min_expected);
  result.cells = pooled.bins;
  result.dof = pooled.dof;
  result.statistic = pooled.statistic;
  result.p_value = ChiSquarePValue(pooled.statistic, pooled.dof);
  std::string worst;
  if (pooled.worst_cell >= 0)
    worst = fmt::format("largest deviation in {}: observed {:.0f}, expected {:.1f}",
                        h.DescribeCell(pooled.worst_cell), h.observed[pooled.worst_cell],
                        h.expected[pooled.worst_cell]);
  if (std::isnan(result.p_value))
    return Fail(result, fmt::format("no p-value with {} degrees of freedom; raise the sample "
                                    "count or the resolution",
                                    pooled.dof));
  // Comparing this way round, a NaN p-value could never pass either
  result.passed = result.p_value > options.significance;
  // A pdf that forgets its support (a cap's pdf left constant over the whole sphere) is the
  // likeliest reason; say so first
  const double total = pooled.expected_total / static_cast<double>(options.samples);
  if (!result.passed && std::abs(total - 1) > 1e-3)
    worst = fmt::format("the pdf integrates to {:.4g} over the {}, not 1; {}", total,
                        DomainName(warp.domain()), worst);
  result.reason = result.passed ? worst
                                : fmt::format("p-value {:.3g} below the level {:.3g}; {}",
                                              result.p_value, options.significance, worst);
  return result;
}

}  // namespace warpreel
