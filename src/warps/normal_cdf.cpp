#include "warps/normal_cdf.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/dual.h"

namespace warpreel {
namespace {

/// Horner evaluation of c[0] + c[1] x + ... + c[N-1] x^(N-1).
template <typename T, int N>
T Poly(const double (&c)[N], T x) {
  T y = T(c[N - 1]);
  for (int i = N - 2; i >= 0; --i) y = y * x + T(c[i]);
  return y;
}

// AS241 PPND16 coefficients (Wichura 1988, Applied Statistics 37(3), 477-484).
// Central region |u - 0.5| <= 0.425, in r = 0.180625 - q^2.
constexpr double kA16[8] = {3.3871328727963666080e0,  1.3314166789178437745e+2,
                            1.9715909503065514427e+3, 1.3731693765509461125e+4,
                            4.5921953931549871457e+4, 6.7265770927008700853e+4,
                            3.3430575583588128105e+4, 2.5090809287301226727e+3};
constexpr double kB16[8] = {1.0,
                            4.2313330701600911252e+1,
                            6.8718700749205790830e+2,
                            5.3941960214247511077e+3,
                            2.1213794301586595867e+4,
                            3.9307895800092710610e+4,
                            2.8729085735721942674e+4,
                            5.2264952788528545610e+3};
// Intermediate tail, r = sqrt(-log min(u, 1-u)) in (1.6, 5], in r - 1.6.
constexpr double kC16[8] = {1.42343711074968357734e0,  4.63033784615654529590e0,
                            5.76949722146069140550e0,  3.64784832476320460504e0,
                            1.27045825245236838258e0,  2.41780725177450611770e-1,
                            2.27238449892691845833e-2, 7.74545014278341407640e-4};
constexpr double kD16[8] = {1.0,
                            2.05319162663775882187e0,
                            1.67638483018380384940e0,
                            6.89767334985100004550e-1,
                            1.48103976427480074590e-1,
                            1.51986665636164571966e-2,
                            5.47593808499534494600e-4,
                            1.05075007164441684324e-9};
// Far tail, r > 5 (min(u, 1-u) < 1.4e-11), in r - 5.
constexpr double kE16[8] = {6.65790464350110377720e0,  5.46378491116411436990e0,
                            1.78482653991729133580e0,  2.96560571828504891230e-1,
                            2.65321895265761230930e-2, 1.24266094738807843860e-3,
                            2.71155556874348757815e-5, 2.01033439929228813265e-7};
constexpr double kF16[8] = {1.0,
                            5.99832206555887937690e-1,
                            1.36929880922735805310e-1,
                            1.48753612908506148525e-2,
                            7.86869131145613259100e-4,
                            1.84631831751005468180e-5,
                            1.42151175831644588870e-7,
                            2.04426310338993978564e-15};

// AS241 PPND7 coefficients, the same three regions with lower-degree rational functions.
constexpr double kA7[4] = {3.3871327179e0, 5.0434271938e1, 1.5929113202e2, 5.9109374720e1};
constexpr double kB7[4] = {1.0, 1.7895169469e1, 7.8757757664e1, 6.7187563600e1};
constexpr double kC7[4] = {1.4234372777e0, 2.7568153900e0, 1.3067284816e0, 1.7023821103e-1};
constexpr double kD7[3] = {1.0, 7.3700164250e-1, 1.2021132975e-1};
constexpr double kE7[4] = {6.6579051150e0, 3.0812263860e0, 4.2868294337e-1, 1.7337203997e-2};
constexpr double kF7[3] = {1.0, 2.4197894225e-1, 1.2258202635e-2};

template <typename T, int NA, int NB, int NC, int ND, int NE, int NF>
T As241(T u, const double (&a)[NA], const double (&b)[NB], const double (&c)[NC],
        const double (&d)[ND], const double (&e)[NE], const double (&f)[NF]) {
  if (std::isnan(ValueOf(u))) return u;
  // q = u - 1/2 is exact for u in [1/4, 1]; the central rational function in r = 0.425^2 - q^2
  T q = u - T(0.5);
  if (abs(q) <= T(0.425)) {
    T r = T(0.180625) - q * q;
    return q * Poly(a, r) / Poly(b, r);
  }
  // Tails: work on the smaller of u and 1 - u (1 - u is exact here), clamped away from 0
  T tail = q < 0 ? u : T(1) - u;
  tail = std::clamp(tail, std::numeric_limits<T>::denorm_min(), T(1));
  T r = sqrt(-log(tail));
  T x =
      r <= T(5) ? Poly(c, r - T(1.6)) / Poly(d, r - T(1.6)) : Poly(e, r - T(5)) / Poly(f, r - T(5));
  return q < 0 ? -x : x;
}

}  // namespace

double InverseNormalCdf(double u) {
  return As241(u, kA16, kB16, kC16, kD16, kE16, kF16);
}

double InverseNormalCdfFast(double u) {
  return As241(u, kA7, kB7, kC7, kD7, kE7, kF7);
}
float InverseNormalCdfFast(float u) {
  return As241(u, kA7, kB7, kC7, kD7, kE7, kF7);
}

double InverseNormalCdfDerivative(double u) {
  return As241(Dual<1>::Variable(u, 0), kA16, kB16, kC16, kD16, kE16, kF16).d[0];
}
double InverseNormalCdfFastDerivative(double u) {
  return As241(Dual<1>::Variable(u, 0), kA7, kB7, kC7, kD7, kE7, kF7).d[0];
}

double NormalCdf(double x) {
  return 0.5 * std::erfc(-x * 0.70710678118654752440);
}

double NormalPdf(double x) {
  return 0.39894228040143267794 * std::exp(-0.5 * x * x);
}

}  // namespace warpreel
