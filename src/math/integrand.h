#pragma once
// Integrands a scene can attach to a stage, so each sample can be drawn with its Monte Carlo
// weight f(x)/pdf(x) and the estimate printed beside it (the seed's opening argument).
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

}  // namespace warpreel
