#pragma once
// Integrands a scene can attach to a stage, so each sample can be drawn with its Monte Carlo
// weight f(x)/pdf(x) and the estimate printed beside it (the seed's opening argument).
#include <cmath>
#include <span>
#include <string_view>

#include "math/vecmath.h"

namespace warpreel {

struct Integrand {
  std::string_view name;
  std::string_view formula;  ///< as drawn in a frame
  double (*f)(const Vec3& w);
  double integral;  ///< the exact value of the integral over the hemisphere
};

/// The integrands by name: "lambertian" is L_o = ∫ L_i ρ/π cos θ dω with L_i = ρ = 1 (so 1);
/// "sky" has L_i = 1 + 2 cos θ, brighter toward the zenith (so 7/3).
std::span<const Integrand> Integrands();
const Integrand* FindIntegrand(std::string_view name);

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

}  // namespace warpreel
