#pragma once
// Wraps a warp written as a struct of static functions into the runtime Warp interface.
//
// A warp struct provides:
//   static constexpr std::string_view kName, kDescription;
//   static constexpr Domain kDomain;  static constexpr int kDimension;
//   static constexpr std::array<ParamSpec, N> kParams;   (std::array<ParamSpec, 0>{} for none)
//   template <typename T> static Vec3T<T> Sample(const T* u, const WarpParams&);
//   static double Pdf(const Vec3& x, const WarpParams&);
// and optionally:
//   static std::array<double, 4> Invert(const Vec3& x, const WarpParams&);
//   static std::string Validate(const WarpParams&);   (extra checks beyond the ParamSpec ranges)
//   static constexpr bool kExpectedToFailCheck = true;
//   static constexpr double kDensityTolerance = 1e-4;   (an approximate map, see Warp)
//   static std::vector<WarpParams> CheckVariants(const WarpParams& defaults);  (for `check`)
#include <fmt/format.h>
#include <cmath>

#include "warps/warp.h"

namespace warpreel {

/// The range checks every warp shares: each listed parameter finite and inside its bounds.
std::string ValidateParamRanges(std::span<const ParamSpec> specs, const WarpParams& params);

template <typename W>
class WarpOf final : public Warp {
 public:
  std::string_view name() const override { return W::kName; }
  std::string_view description() const override { return W::kDescription; }
  Domain domain() const override { return W::kDomain; }
  int dimension() const override { return W::kDimension; }
  std::span<const ParamSpec> params() const override {
    return {W::kParams.data(), W::kParams.size()};
  }
  bool expected_to_fail_check() const override {
    if constexpr (requires { W::kExpectedToFailCheck; }) return W::kExpectedToFailCheck;
    return false;
  }
  double density_tolerance() const override {
    if constexpr (requires { W::kDensityTolerance; }) return W::kDensityTolerance;
    return 0;
  }
  std::vector<WarpParams> check_variants() const override {
    if constexpr (requires { W::CheckVariants(defaults()); }) return W::CheckVariants(defaults());
    return {};
  }
  Vec3 sample(std::span<const double> u, const WarpParams& params) const override {
    return W::template Sample<double>(u.data(), params);
  }
  Vec3f sample(std::span<const float> u, const WarpParams& params) const override {
    return W::template Sample<float>(u.data(), params);
  }
  void sample_each(const double* u, int stride, int n, const WarpParams& params,
                   Vec3* out) const override {
    if constexpr (requires { W::SampleEach(u, stride, n, params, out); }) {
      W::SampleEach(u, stride, n, params, out);
    } else {
      for (int i = 0; i < n; ++i)
        out[i] = W::template Sample<double>(u + std::size_t(i) * stride, params);
    }
  }
  double pdf(const Vec3& x, const WarpParams& params) const override { return W::Pdf(x, params); }
  bool invertible() const override {
    return requires(const Vec3& x, const WarpParams& p) {
      W::Invert(x, p);
    };
  }
  std::optional<std::array<double, 4>> invert(const Vec3& x,
                                              const WarpParams& params) const override {
    if constexpr (requires { W::Invert(x, params); }) return W::Invert(x, params);
    return std::nullopt;
  }
  /// Sample run on dual numbers, u_i seeded with e_i; a warp of 4 uniforms has no square
  /// Jacobian, and gives none.
  std::optional<std::array<Vec3, 3>> derivatives(std::span<const double> u,
                                                 const WarpParams& params) const override {
    if constexpr (W::kDimension == 2 || W::kDimension == 3) {
      constexpr int N = W::kDimension;
      std::array<Dual<N>, N> ud;
      for (int i = 0; i < N; ++i) ud[i] = Dual<N>::Variable(u[i], i);
      const Vec3T<Dual<N>> x = W::template Sample<Dual<N>>(ud.data(), params);
      std::array<Vec3, 3> columns{};
      for (int i = 0; i < N; ++i) columns[i] = {x.x.d[i], x.y.d[i], x.z.d[i]};
      return columns;
    } else {
      (void)u, (void)params;
      return std::nullopt;
    }
  }
  std::string validate(const WarpParams& p) const override {
    std::string message = ValidateParamRanges(params(), p);
    if constexpr (requires { W::Validate(p); })
      if (message.empty()) message = W::Validate(p);
    return message;
  }
};

}  // namespace warpreel
