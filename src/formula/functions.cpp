#include "formula/functions.h"

#include <muParser.h>

#include <algorithm>
#include <cmath>

#include "math/vecmath.h"
#include "warps/normal_cdf.h"

namespace warpreel::formula {
namespace {

// muparser takes plain function pointers; the std overload sets need picking
double Cbrt(double x) {
  return std::cbrt(x);
}
double Log(double x) {
  return std::log(x);
}
double Log1p(double x) {
  return std::log1p(x);
}
double Expm1(double x) {
  return std::expm1(x);
}
double Pow(double x, double y) {
  return std::pow(x, y);
}
double Atan2(double y, double x) {
  return std::atan2(y, x);
}
double Hypot(double x, double y) {
  return std::hypot(x, y);
}
double Erf(double x) {
  return std::erf(x);
}
double Floor(double x) {
  return std::floor(x);
}
double Ceil(double x) {
  return std::ceil(x);
}
double Fract(double x) {
  return x - std::floor(x);
}
double Clamp(double x, double lo, double hi) {
  return std::min(std::max(x, lo), hi);
}
/// The quantile of the standard normal, Phi^-1(u).
double NormalIcdf(double u) {
  return InverseNormalCdf(u);
}
/// erf^-1(y) = Phi^-1((y + 1)/2) / sqrt 2, through the quantile's full relative precision.
double Erfinv(double y) {
  if (!(y > -1 && y < 1)) return y == 1 ? INFINITY : y == -1 ? -INFINITY : NAN;
  // For y near -1, (y + 1)/2 keeps its digits; near +1 use the symmetry erfinv(-y) = -erfinv(y)
  return y <= 0 ? InverseNormalCdf((1 + y) / 2) / std::sqrt(2.0)
                : -InverseNormalCdf((1 - y) / 2) / std::sqrt(2.0);
}

constexpr std::string_view kFunctions[] = {
    // muparser's own
    "sqrt", "exp", "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "abs",
    "sign", "min", "max",
    // ours
    "cbrt", "log", "log1p", "expm1", "pow", "atan2", "hypot", "erf", "erfinv", "normal_icdf",
    "floor", "ceil", "fract", "clamp"};
constexpr std::string_view kConstants[] = {"pi", "e"};

}  // namespace

void DefineFunctions(mu::Parser& p) {
  p.DefineFun("cbrt", Cbrt);
  p.DefineFun("log", Log);
  p.DefineFun("log1p", Log1p);
  p.DefineFun("expm1", Expm1);
  p.DefineFun("pow", Pow);
  p.DefineFun("atan2", Atan2);
  p.DefineFun("hypot", Hypot);
  p.DefineFun("erf", Erf);
  p.DefineFun("erfinv", Erfinv);
  p.DefineFun("normal_icdf", NormalIcdf);
  p.DefineFun("floor", Floor);
  p.DefineFun("ceil", Ceil);
  p.DefineFun("fract", Fract);
  p.DefineFun("clamp", Clamp);
  p.DefineConst("pi", Pi<double>);
  p.DefineConst("e", std::exp(1.0));
}

std::span<const std::string_view> FunctionNames() {
  return kFunctions;
}
std::span<const std::string_view> ConstantNames() {
  return kConstants;
}

}  // namespace warpreel::formula
