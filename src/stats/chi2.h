#pragma once
// Pearson's chi-square goodness-of-fit test of a warp's samples against its pdf, after Mitsuba 3's
// chi2.py and Nori's warptest: independent samples binned on the grid of stats/grid.h, expected
// counts from integrating the pdf over each cell, cells expecting fewer than 5 samples pooled,
// a sample where the pdf is 0 or that is not finite an outright failure, and p from the
// regularized upper incomplete gamma function.
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "stats/grid.h"
#include "warps/warp.h"

namespace warpreel {

struct ChiSquareOptions {
  std::uint64_t samples = 1'000'000;
  std::uint64_t seed = 1;      ///< of the sample stream; the same seed gives the same verdict
  int resolution = 51;         ///< cells per axis of a planar grid (odd; see GridResolution)
  double significance = 0.01;  ///< level of this one test (already Sidak-corrected for many)
  double min_expected = 5;     ///< cells expecting fewer samples are pooled into one
};

struct ChiSquareResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string warp;    ///< the warp's name
  std::string params;  ///< its parameters, as DescribeParams writes them
  std::uint64_t samples = 0;
  int cells = 0;  ///< bins of the statistic, after pooling
  double statistic = kNaN;
  int dof = 0;
  double p_value = kNaN;
  double significance = kNaN;  ///< the level p was compared against
  bool passed = false;
  std::string reason;  ///< why it failed, or the worst cell when it passed
};

/// Pearson's statistic over cells, the ones expecting fewer than min_expected pooled.
struct PooledStatistic {
  double statistic = 0;
  int bins = 0;               ///< unpooled cells plus the pool (cells expecting 0 are none)
  int dof = 0;                ///< bins - 1: the total count is fixed
  double expected_total = 0;  ///< sum over all bins, pool included: nothing is dropped
  double observed_total = 0;
  int zero_cell = -1;   ///< a cell with samples but expecting none (statistic = inf)
  int worst_cell = -1;  ///< the unpooled cell contributing most to the statistic
};

/// Pools as Mitsuba 3 does: cells by increasing expectation, into one pool until it expects at
/// least min_expected; every other cell is its own bin.
PooledStatistic PoolCells(std::span<const double> observed, std::span<const double> expected,
                          double min_expected);

/// P(X >= statistic) for X ~ chi-square(dof): gamma_q(dof/2, statistic/2); NaN for dof < 1 or a
/// NaN statistic.
double ChiSquarePValue(double statistic, int dof);

/// Per-test level keeping the family-wise level alpha over `tests` independent tests (Sidak).
double SidakSignificance(double alpha, int tests);

/// "alpha_x=0.05 alpha_y=0.6 wi=(0.985,0,0.174)": the parameters the warp reads; "" if none.
std::string DescribeParams(const Warp& warp, const WarpParams& params);

/// Runs the test. When histogram is given it receives the observed and expected counts.
ChiSquareResult ChiSquareTest(const Warp& warp, const WarpParams& params,
                              const ChiSquareOptions& options, Histogram* histogram = nullptr);

}  // namespace warpreel
