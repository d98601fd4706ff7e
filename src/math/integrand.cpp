#include "math/integrand.h"

namespace warpreel {
namespace {

double Lambertian(const Vec3& w) {
  return std::max(w.z, 0.0) * InvPi<double>;
}
double Sky(const Vec3& w) {
  return (1 + 2 * std::max(w.z, 0.0)) * Lambertian(w);
}

constexpr Integrand kIntegrands[] = {
    {"lambertian", "L_o = ∫ L_i ρ/π cos θ dω", Lambertian, 1.0},
    {"sky", "L_o = ∫ (1 + 2cos θ) ρ/π cos θ dω", Sky, 7.0 / 3.0},
};

}  // namespace

std::span<const Integrand> Integrands() {
  return kIntegrands;
}

const Integrand* FindIntegrand(std::string_view name) {
  for (const Integrand& i : kIntegrands)
    if (i.name == name) return &i;
  return nullptr;
}

double ExpCosine::I() const {
  return 2 * Pi<double> * std::expm1(theta) / theta;
}
double ExpCosine::dI() const {
  return 2 * Pi<double> * (std::exp(theta) * (theta - 1) + 1) / (theta * theta);
}
double ExpCosine::UniformCovarianceTimesN() const {
  // Under uniform sampling p = 1/2π and z ~ U[0,1]: ∫ h h'/p dω = 4π² ∫ z e^{2θz} dz
  double t2 = 2 * theta;
  double moment = 4 * Pi<double> * Pi<double> * (std::exp(t2) * (t2 - 1) + 1) / (t2 * t2);
  return moment - I() * dI();
}

}  // namespace warpreel
