#include "stats/estimator.h"

#include <cmath>

#include "math/rng.h"

namespace warpreel {
namespace {

constexpr double kTwoPi = 2 * Pi<double>;

// Midpoint rule over (φ, z = cos θ) on the hemisphere, where dω = dφ dz.
template <typename F>
double IntegrateHemisphere(F&& f, int n_phi = 256, int n_z = 2048) {
  double sum = 0;
  for (int j = 0; j < n_z; ++j) {
    double z = (j + 0.5) / n_z;
    double r = std::sqrt(OneMinusSqr(z));
    for (int i = 0; i < n_phi; ++i) {
      double phi = kTwoPi * (i + 0.5) / n_phi;
      sum += f(Vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
  }
  return sum * kTwoPi / (static_cast<double>(n_phi) * n_z);
}

// One term of each estimator at a sampled direction: value/pdf (0 where the pdf is 0).
struct Term {
  double f = 0, df = 0;
};

Term TermAt(const EstimatorSpec& spec, Pcg32& rng) {
  double u[4] = {rng.NextDouble(), rng.NextDouble(), 0.5, 0.5};
  Vec3 w = spec.warp->sample(std::span<const double>(u, 4), spec.params);
  double pdf = spec.warp->pdf(w, spec.params);
  if (!(pdf > 0)) return {};
  if (spec.quantity == Quantity::Integral) return {spec.integrand->f(w) / pdf, 0};
  return {spec.gradient.h(w) / pdf, spec.gradient.dh(w) / pdf};
}

}  // namespace

double EstimatorRun::ci99() const {
  return values.empty() ? 0.0 : 2.576 * std::sqrt(variance / static_cast<double>(values.size()));
}

double SecondMoment(const EstimatorSpec& spec) {
  return IntegrateHemisphere([&](const Vec3& w) {
    double pdf = spec.warp->pdf(w, spec.params);
    double f = spec.integrand->f(w);
    return pdf > 0 ? f * f / pdf : 0.0;
  });
}

double CovarianceTimesN(const EstimatorSpec& spec) {
  const ExpCosine& g = spec.gradient;
  double moment = IntegrateHemisphere([&](const Vec3& w) {
    double pdf = spec.warp->pdf(w, spec.params);
    return pdf > 0 ? g.h(w) * g.dh(w) / pdf : 0.0;
  });
  return moment - g.I() * g.dI();
}

EstimatorRun RunEstimator(const EstimatorSpec& spec) {
  EstimatorRun run;
  run.values.reserve(static_cast<std::size_t>(spec.estimates));
  for (int m = 0; m < spec.estimates; ++m) {
    // Each estimate has its own stream, so estimate m is the same whatever M is
    Pcg32 y(spec.seed, 2 * static_cast<std::uint64_t>(m)),
        z(spec.seed, 2 * static_cast<std::uint64_t>(m) + 1);
    double sum_f = 0, sum_df = 0;
    for (int i = 0; i < spec.samples; ++i) {
      Term t = TermAt(spec, y);
      sum_f += t.f;
      sum_df += spec.quantity == Quantity::GradientIndependent ? TermAt(spec, z).df : t.df;
    }
    double n = spec.samples;
    double value = spec.quantity == Quantity::Integral
                       ? sum_f / n
                       : (sum_f / n - spec.gradient.target) * (sum_df / n);
    run.values.push_back(value);
  }
  double sum = 0, sum2 = 0;
  for (double v : run.values) sum += v;
  double m = static_cast<double>(run.values.size());
  run.mean = sum / m;
  for (double v : run.values) sum2 += (v - run.mean) * (v - run.mean);
  run.variance = m > 1 ? sum2 / (m - 1) : 0.0;
  if (spec.quantity == Quantity::Integral) {
    run.truth = spec.integrand->integral;
    run.predicted_mean = run.truth;
    run.predicted_variance = (SecondMoment(spec) - run.truth * run.truth) / spec.samples;
  } else {
    run.truth = spec.gradient.gradient();
    // The seed: E[f'(⟨I⟩)⟨I'⟩] = f'(I) I' + Cov(⟨I⟩, ⟨I'⟩) when the samples are shared
    run.predicted_mean = run.truth;
    if (spec.quantity == Quantity::GradientCorrelated) {
      bool uniform = spec.warp->name() == "uniform_hemisphere";
      run.predicted_mean +=
          (uniform ? spec.gradient.UniformCovarianceTimesN() : CovarianceTimesN(spec)) /
          spec.samples;
    }
  }
  return run;
}

}  // namespace warpreel
