#pragma once
// A Monte Carlo estimator as a chart of a scene describes it: an integrand, a sampling warp with
// its pdf, N samples per estimate, M estimates, a seed. Running it is stats/estimator.h's.
#include <cstdint>

#include "math/integrand.h"
#include "warps/warp.h"

namespace warpreel {

enum class Quantity {
  Integral,             ///< ⟨I⟩ = (1/N) Σ f(ω)/pdf(ω)
  GradientCorrelated,   ///< f'(⟨I(θ)⟩_Y) ⟨I'(θ)⟩_Y: the same samples for both
  GradientIndependent,  ///< f'(⟨I(θ)⟩_Y) ⟨I'(θ)⟩_Z: independent samples Y and Z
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

}  // namespace warpreel
