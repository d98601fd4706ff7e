#pragma once
// Running a Monte Carlo estimator (scene/estimator_spec.h: an integrand, a sampling warp with its
// pdf, N samples per estimate, M estimates, a seed) gives the M estimates and, beside them, what
// the seed's formulas predict (variance of importance sampling; the bias of a gradient that reuses
// its samples), so a chart can draw the statistics computed, not hand-typed ones.
#include <cstdint>
#include <string_view>
#include <vector>

#include "scene/estimator_spec.h"

namespace warpreel {

struct EstimatorRun {
  std::vector<double> values;     ///< the M estimates, in order
  double mean = 0, variance = 0;  ///< of the estimates (variance with M − 1)
  double truth = 0;               ///< the exact value estimated (I, or the true gradient)
  double predicted_mean = 0;      ///< truth, plus Cov/N for the correlated gradient
  double predicted_variance = 0;  ///< the seed's V[⟨A⟩] = (E[(f/p)²] − A²)/N, for integrals
  /// Half-width of the 99% confidence interval of the mean: 2.576 sqrt(variance / M).
  double ci99() const;
};

EstimatorRun RunEstimator(const EstimatorSpec& spec);

/// ∫ F(ω)²/p(ω) dω over the hemisphere by a (φ, cos θ) midpoint rule (the second moment of one
/// term F/p under sampling p), for the predicted variance.
double SecondMoment(const EstimatorSpec& spec);

/// N Cov(⟨I⟩, ⟨I'⟩) for the spec's warp by quadrature (equal to the closed form for uniform).
double CovarianceTimesN(const EstimatorSpec& spec);

}  // namespace warpreel
