// The statistics the chart panels draw are the statistics computed, and they agree with the
// seed's formulas: importance sampling's variance and a shared-sample gradient's covariance bias.
#include <catch2/catch.hpp>

#include "math/error.h"
#include "render/chart.h"
#include "scene/load.h"
#include "stats/estimator.h"

using namespace warpreel;

namespace {

EstimatorSpec Sky(const char* warp, int n, int m) {
  EstimatorSpec spec;
  spec.warp = FindWarp(warp);
  spec.integrand = FindIntegrand("sky");
  spec.samples = n;
  spec.estimates = m;
  spec.seed = 11;
  return spec;
}

EstimatorSpec Gradient(Quantity q, int n, int m) {
  EstimatorSpec spec;
  spec.warp = FindWarp("uniform_hemisphere");
  spec.quantity = q;
  spec.gradient = {1.0, 6.0};
  spec.samples = n;
  spec.estimates = m;
  spec.seed = 21;
  return spec;
}

}  // namespace

TEST_CASE("the sky's estimators are unbiased and their variance is the seed's prediction",
          "[estimator]") {
  for (const char* warp : {"uniform_hemisphere", "cosine_hemisphere"}) {
    INFO(warp);
    EstimatorRun run = RunEstimator(Sky(warp, 16, 20000));
    CHECK(run.truth == Approx(7.0 / 3.0));
    CHECK(std::abs(run.mean - run.truth) < run.ci99());
    // The sample variance of M estimates has relative sd sqrt(2/(M-1)) (about 1%); allow 5%
    CHECK(run.variance == Approx(run.predicted_variance).epsilon(0.05));
  }
}

TEST_CASE("cosine sampling's variance is 13.9 times smaller for the sky, as computed by hand",
          "[estimator]") {
  // Uniform: one term is 2z + 4z², z ~ U[0,1]: E = 7/3, E[t²] = 4/3 + 4 + 16/5. Cosine: one term
  // is 1 + 2z with z of density 2z: E[t²] = 1 + 8/3 + 2.
  double mean2 = 49.0 / 9.0;
  double uniform = 4.0 / 3 + 4 + 16.0 / 5 - mean2, cosine = 1 + 8.0 / 3 + 2 - mean2;
  EstimatorRun u = RunEstimator(Sky("uniform_hemisphere", 8, 20000));
  EstimatorRun c = RunEstimator(Sky("cosine_hemisphere", 8, 20000));
  CHECK(u.predicted_variance == Approx(uniform / 8).epsilon(1e-4));
  CHECK(c.predicted_variance == Approx(cosine / 8).epsilon(1e-4));
  CHECK(u.variance / c.variance == Approx(uniform / cosine).epsilon(0.08));
}

TEST_CASE("the closed-form covariance matches quadrature", "[estimator]") {
  EstimatorSpec spec = Gradient(Quantity::GradientCorrelated, 4, 1);
  CHECK(spec.gradient.UniformCovarianceTimesN() == Approx(CovarianceTimesN(spec)).epsilon(1e-5));
  CHECK(spec.gradient.I() == Approx(2 * Pi<double> * (std::exp(1.0) - 1)));
  CHECK(spec.gradient.dI() == Approx(2 * Pi<double>));
}

TEST_CASE("independent samples give an unbiased gradient and shared ones are offset by Cov",
          "[estimator]") {
  EstimatorRun independent = RunEstimator(Gradient(Quantity::GradientIndependent, 4, 40000));
  CHECK(std::abs(independent.mean - independent.truth) < independent.ci99());
  EstimatorRun correlated = RunEstimator(Gradient(Quantity::GradientCorrelated, 4, 40000));
  double cov = correlated.predicted_mean - correlated.truth;
  CHECK(
      cov ==
      Approx(Gradient(Quantity::GradientCorrelated, 4, 1).gradient.UniformCovarianceTimesN() / 4));
  CHECK(cov > 3 * correlated.ci99());  // the bias is far outside the noise...
  CHECK(std::abs(correlated.mean - correlated.predicted_mean) <
        correlated.ci99());  // ...and is Cov
}

TEST_CASE("chart scenes load, and bad estimator values are located", "[estimator]") {
  for (const char* name : {"variance_reduction", "gradient_bias"}) {
    Scene scene = LoadScene(name);
    std::vector<ChartData> charts = PrepareCharts(scene);
    REQUIRE(charts.size() == scene.panels.size());
    for (const ChartData& c : charts) CHECK(c.range[0] < c.range[1]);
  }
  auto error = [](const std::string& text) {
    try {
      ParseScene(text, "c.toml", "c");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string base = "[[panel]]\nkind = \"histogram\"\nwarp = \"uniform_hemisphere\"\n";
  CHECK_THAT(error(base), Catch::Contains("needs integrand"));
  CHECK_THAT(error(base + "integrand = \"skye\"\n"), Catch::Contains("did you mean \"sky\""));
  CHECK_THAT(error(base + "integrand = \"sky\"\nsamples = 0\n"),
             Catch::StartsWith("c.toml:5:11: samples must lie in"));
  CHECK_THAT(error(base + "integrand = \"sky\"\nsamples = 100000\nestimates = 100000\n"),
             Catch::Contains("draws; keep it under"));
  CHECK_THAT(error("[[panel]]\nkind = \"histogram\"\nwarp = \"square\"\nintegrand = \"sky\"\n"),
             Catch::Contains("over the hemisphere"));
}

TEST_CASE("estimates pile up over a step, then hold", "[estimator]") {
  CHECK(EstimatesShown(1000, 0, 5) == 1);
  CHECK(EstimatesShown(1000, 2, 5) == 500);
  CHECK(EstimatesShown(1000, 4, 5) == 1000);
  CHECK(EstimatesShown(1000, 4.9, 5) == 1000);
}
