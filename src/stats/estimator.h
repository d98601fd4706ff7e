#pragma once
// Monte Carlo estimators as data: an integrand, a sampling warp with its pdf, N samples per
// estimate, M estimates, a seed. Running one gives the M estimates and, beside them, what the
// seed's formulas predict (variance of importance sampling; the bias of a gradient that reuses
// its samples), so a chart can draw the statistics computed, not hand-typed ones.
#include <cstdint>
#include <string_view>
#include <vector>

#include "math/integrand.h"
#include "warps/warp.h"

namespace warpreel {

enum class Quantity {
  Integral,             ///< ⟨I⟩ = (1/N) Σ f(ω)/pdf(ω)
  GradientCorrelated,   ///< f'(⟨I(θ)⟩_Y) ⟨I'(θ)⟩_Y: the same samples for both
  GradientIndependent,  ///< f'(⟨I(θ)⟩_Y) ⟨I'(θ)⟩_Z: independent samples Y and Z
};

/// h_θ(ω) = exp(θ cos θ_ω) over the hemisphere, whose I, I' and the covariance of their uniform
/// estimators have closed forms. The objective is f(y) = (y − target)²/2, so f'(y) = y − target.
struct ExpCosine {
  double theta = 1.0;
  double target = 0.0;
  double h(const Vec3& w) const { return std::exp(theta * w.z); }
  double dh(const Vec3& w) const { return w.z * std::exp(theta * w.z); }
  double I() const;   ///< 2π (e^θ − 1)/θ
  double dI() const;  ///< 2π (e^θ(θ − 1) + 1)/θ²
  double gradient() const { return (I() - target) * dI(); }
  /// N Cov(⟨I⟩, ⟨I'⟩) for uniform hemisphere sampling: ∫ h h'/p dω − I I', in closed form.
  double UniformCovarianceTimesN() const;
};

struct EstimatorSpec {
  const Warp* warp = nullptr;
  WarpParams params;
  Quantity quantity = Quantity::Integral;
  const Integrand* integrand = nullptr;  ///< for Quantity::Integral
  ExpCosine gradient;                    ///< for the gradient quantities
  int samples = 16;                      ///< N per estimate
  int estimates = 2000;                  ///< M
  std::uint64_t seed = 1;
};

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
