// The chi-square test: its p-values, its verdicts on right and wrong warps, and every warp's.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>

#include "math/names.h"
#include "stats/chi2.h"
#include "stats/suite.h"
#include "warps/adapter.h"
#include "warps/hemisphere.h"
#include "warps/triangle.h"

namespace warpreel {
namespace {

/// Cosine-weighted samples that claim the uniform hemisphere's pdf: the test must notice.
struct CosineClaimingUniform : CosineHemisphere {
  static constexpr std::string_view kName = "cosine_claiming_uniform";
  static double Pdf(const Vec3& w, const WarpParams&) {
    return w.z >= 0 ? UniformHemispherePdf() : 0;
  }
};

/// The uniform hemisphere, except that one sample in a thousand is NaN.
struct SometimesNaN : UniformHemisphere {
  static constexpr std::string_view kName = "sometimes_nan";
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams& p) {
    if (u[0] < T(0.001)) return Vec3T<T>(std::numeric_limits<T>::quiet_NaN());
    return UniformHemisphere::Sample(u, p);
  }
};

/// Uniform on the square, with a pdf that claims only its right half.
struct ClaimsRightHalf {
  static constexpr std::string_view kName = "claims_right_half";
  static constexpr std::string_view kDescription = "";
  static constexpr Domain kDomain = Domain::Square;
  static constexpr int kDimension = 2;
  static constexpr std::array<ParamSpec, 0> kParams{};
  template <typename T>
  static Vec3T<T> Sample(const T* u, const WarpParams&) {
    return {u[0], u[1], T(0)};
  }
  static double Pdf(const Vec3& x, const WarpParams&) { return x.x >= 0.5 && x.x < 1 ? 2.0 : 0.0; }
};

/// The area of the unit disk inside [x0, x1] x [0, y] (negative for y < 0), exactly.
double DiskAreaBelow(double x0, double x1, double y) {
  auto primitive = [](double x) { return 0.5 * (x * SafeSqrt(1 - x * x) + std::asin(x)); };
  double h = std::min(std::abs(y), 1.0), c = SafeSqrt(1 - h * h);
  // Below y the disk is the full strip for |x| < c and the cap sqrt(1 - x^2) outside it
  auto clipped = [&](double a, double b) {
    return std::max(0.0, std::min(b, x1) - std::max(a, x0));
  };
  double area = h * clipped(-c, c);
  for (auto [a, b] : {std::pair{-1.0, -c}, std::pair{c, 1.0}}) {
    double lo = std::max(a, x0), hi = std::min(b, x1);
    if (hi > lo) area += primitive(hi) - primitive(lo);
  }
  return std::copysign(area, y);
}

ChiSquareOptions Modest(std::uint64_t seed = 7) {
  ChiSquareOptions options;
  options.samples = 100'000;
  options.resolution = 25;
  options.seed = seed;
  return options;
}

}  // namespace

TEST_CASE("chi-square p-values match tabulated critical values", "[stats]") {
  // Upper 5% points of the chi-square distribution (Abramowitz & Stegun, table 26.8)
  CHECK(ChiSquarePValue(3.841458820694124, 1) == Approx(0.05).epsilon(1e-9));
  CHECK(ChiSquarePValue(18.307038053275146, 10) == Approx(0.05).epsilon(1e-9));
  CHECK(ChiSquarePValue(124.34211340400407, 100) == Approx(0.05).epsilon(1e-9));
  // With two degrees of freedom the tail is exp(-x/2)
  CHECK(ChiSquarePValue(2.0, 2) == Approx(std::exp(-1.0)).epsilon(1e-12));
  CHECK(ChiSquarePValue(0.0, 5) == 1.0);
  CHECK(ChiSquarePValue(1e6, 100) == 0.0);
  CHECK(std::isnan(ChiSquarePValue(std::nan(""), 10)));
  CHECK(std::isnan(ChiSquarePValue(3.0, 0)));
}

TEST_CASE("the Sidak level keeps the family-wise level", "[stats]") {
  CHECK(SidakSignificance(0.01, 1) == Approx(0.01).epsilon(1e-12));
  double level = SidakSignificance(0.01, 40);
  CHECK(1 - std::pow(1 - level, 40) == Approx(0.01).epsilon(1e-9));
}

TEST_CASE("a correct warp passes and its histogram keeps all the mass", "[stats]") {
  const Warp* cosine = FindWarp("cosine_hemisphere");
  REQUIRE(cosine);
  Histogram h;
  ChiSquareResult result = ChiSquareTest(*cosine, {}, Modest(), &h);
  INFO(result.reason);
  CHECK(result.passed);
  CHECK(result.p_value > 0.01);
  CHECK(h.resolution == std::array<int, 3>{51, 25, 1});
  double expected = std::accumulate(h.expected.begin(), h.expected.end(), 0.0);
  double observed = std::accumulate(h.observed.begin(), h.observed.end(), 0.0);
  CHECK(expected == Approx(100'000).epsilon(1e-7));
  CHECK(observed == 100'000);
  PooledStatistic pooled = PoolCells(h.observed, h.expected, 5);
  CHECK(pooled.expected_total == Approx(expected).epsilon(1e-12));
  CHECK(pooled.observed_total == observed);
  CHECK(pooled.dof == result.dof);
  // The same seed gives the same statistic
  CHECK(ChiSquareTest(*cosine, {}, Modest()).statistic == result.statistic);
}

TEST_CASE("pooling merges the cells below the threshold and drops none", "[stats]") {
  std::vector<double> expected{1, 2, 0, 10, 3, 20}, observed{0, 3, 0, 11, 2, 19};
  PooledStatistic pooled = PoolCells(observed, expected, 5);
  // 1 + 2 + 3 pool to 6 >= 5; 10 and 20 stay; the empty cell is no bin
  CHECK(pooled.bins == 3);
  CHECK(pooled.dof == 2);
  CHECK(pooled.expected_total == 36);
  CHECK(pooled.observed_total == 35);
  CHECK(pooled.statistic == Approx(1.0 / 6 + 1.0 / 10 + 1.0 / 20));
  // A pool below the threshold takes the next cell too
  PooledStatistic topped =
      PoolCells(std::vector<double>{1, 9, 9}, std::vector<double>{1, 8, 10}, 5);
  CHECK(topped.bins == 2);
  CHECK(topped.expected_total == 19);
  // A count in a cell expecting nothing makes the statistic infinite and p zero
  PooledStatistic zero = PoolCells(std::vector<double>{1, 9}, std::vector<double>{0, 10}, 5);
  CHECK(zero.zero_cell == 0);
  CHECK(ChiSquarePValue(zero.statistic, zero.dof) == 0);
}

TEST_CASE("expected counts are exact far below the noise where the rim grazes a cell", "[stats]") {
  const Warp* disk = FindWarp("uniform_disk_polar");
  REQUIRE(disk);
  const int n = 51;
  const double samples = 1e6;
  Histogram h = ExpectedHistogram(*disk, {}, n, samples);
  double worst = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x0 = -1 + 2.0 * i / n, x1 = -1 + 2.0 * (i + 1) / n;
      double y0 = -1 + 2.0 * j / n, y1 = -1 + 2.0 * (j + 1) / n;
      double exact = samples * (DiskAreaBelow(x0, x1, y1) - DiskAreaBelow(x0, x1, y0)) / Pi<double>;
      double error = std::abs(h.expected[h.Index(i, j)] - exact) / std::sqrt(std::max(exact, 1.0));
      worst = std::max(worst, error);
    }
  // In units of each cell's noise sqrt(E)
  CHECK(worst < 0.01);
}

TEST_CASE("a wrong pdf fails", "[stats]") {
  WarpOf<CosineClaimingUniform> wrong;
  ChiSquareResult result = ChiSquareTest(wrong, {}, Modest());
  INFO(result.reason);
  CHECK_FALSE(result.passed);
  CHECK(result.p_value < 1e-10);
}

TEST_CASE("a NaN sample fails", "[stats]") {
  WarpOf<SometimesNaN> nan;
  ChiSquareResult result = ChiSquareTest(nan, {}, Modest());
  CHECK_FALSE(result.passed);
  CHECK_THAT(result.reason, Catch::Contains("non-finite"));
}

TEST_CASE("a sample in a cell expecting none fails and names the cell", "[stats]") {
  WarpOf<ClaimsRightHalf> half;
  ChiSquareResult result = ChiSquareTest(half, {}, Modest());
  CHECK_FALSE(result.passed);
  CHECK_THAT(result.reason, Catch::Contains("integrates to 0") && Catch::Contains("cell ("));
}

TEST_CASE("grid coordinates round-trip for every domain", "[stats]") {
  const WarpParams params = FindWarp("triangle_fold")->defaults();
  for (Domain domain :
       {Domain::Square, Domain::Cube, Domain::Disk, Domain::Hemisphere, Domain::Sphere,
        Domain::Strip, Domain::Plane, Domain::Space, Domain::Triangle}) {
    GridMap map = MakeGridMap(domain, params);
    for (Vec3 s : {Vec3(0.3, 0.7, 0.2), Vec3(0.91, 0.04, 0.55)}) {
      if (map.dims == 2) s.z = 0;
      double jacobian = 0;
      Vec3 back = map.ToGrid(map.FromGrid(s, &jacobian));
      INFO(DomainName(domain) << " s = " << s.x << " " << s.y << " " << s.z);
      CHECK(jacobian > 0);
      CHECK(glm::length(back - s) < 1e-12);
    }
  }
}

TEST_CASE("a triangle's grid frame holds it at half the rectangle, p bottom left when it can",
          "[stats]") {
  auto rectangle_area = [](const GridMap& map) {
    return (map.axes[0].hi - map.axes[0].lo) * (map.axes[1].hi - map.axes[1].lo);
  };
  const Warp& fold = *FindWarp("triangle_fold");
  // r projects inside p -> q: the frame is the scene's own, p at the origin
  WarpParams params = fold.defaults();
  auto [p, q, r] = TriangleVertices(params);
  GridMap map = MakeGridMap(Domain::Triangle, params);
  CHECK(glm::length(map.origin - p) < 1e-12);
  CHECK(glm::dot(map.e1, glm::normalize(q - p)) > 1 - 1e-12);
  Vec3 to_r = map.ToAxes(r);
  CHECK(to_r.y > 0);
  double area = 0.5 * glm::length(glm::cross(q - p, r - p));
  CHECK(rectangle_area(map) == Approx(2 * area).epsilon(1e-12));

  // r beyond q: the longest edge, p -> r, is the base instead
  p = Vec3(0, 0, 0), q = Vec3(1, 0, 0), r = Vec3(3, 1, 0);
  *params.Vector("p") = p, *params.Vector("q") = q, *params.Vector("r") = r;
  map = MakeGridMap(Domain::Triangle, params);
  area = 0.5 * glm::length(glm::cross(q - p, r - p));
  CHECK(rectangle_area(map) == Approx(2 * area).epsilon(1e-12));
  for (const Vec3& v : {p, q, r}) {
    Vec3 a = map.ToAxes(v);
    CHECK(a.y >= -1e-12);
  }
}

TEST_CASE("the naive barycentric triangle map is rejected", "[stats]") {
  const Warp* naive = FindWarp("triangle_barycentric_naive");
  if (!naive) {
    WARN("triangle_barycentric_naive is not registered yet");
    return;
  }
  REQUIRE(naive->expected_to_fail_check());
  ChiSquareResult result = ChiSquareTest(*naive, {}, Modest());
  INFO(result.reason);
  CHECK_FALSE(result.passed);
}

TEST_CASE("every registered warp gets its expected verdict", "[stats][chi2]") {
  std::vector<CheckCase> cases = CheckCases(AllWarps());
  std::vector<ChiSquareResult> results = RunChiSquareTests(cases, Modest(2024), 0.01, 2);
  for (size_t i = 0; i < cases.size(); ++i) {
    INFO(results[i].warp << " " << results[i].params << ": p = " << results[i].p_value << "; "
                         << results[i].reason);
    CHECK(results[i].passed == !cases[i].warp->expected_to_fail_check());
  }
}

TEST_CASE("misspelt names get a suggestion", "[stats][names]") {
  std::vector<std::string_view> names{"cosine_hemisphere", "uniform_hemisphere", "ggx_ndf",
                                      "ggx_vndf", "square"};
  CHECK(DidYouMean("cosine_hemispher", names) == "; did you mean \"cosine_hemisphere\"?");
  CHECK(DidYouMean("cosien_hemisphere", names) == "; did you mean \"cosine_hemisphere\"?");
  CHECK(DidYouMean("ggx", names) == "; did you mean \"ggx_ndf\" or \"ggx_vndf\"?");
  CHECK(DidYouMean("SQUARE", names) == "; did you mean \"square\"?");
  CHECK(DidYouMean("banana", names).empty());
  // The right words in another order, or some of them: the fewest other words first
  std::vector<std::string_view> disks{"uniform_disk_polar", "uniform_disk_concentric",
                                      "uniform_hemisphere", "cosine_hemisphere"};
  CHECK(DidYouMean("concentric_disk", disks) == "; did you mean \"uniform_disk_concentric\"?");
  CHECK(DidYouMean("hemisphere_cosine", disks) == "; did you mean \"cosine_hemisphere\"?");
  CHECK(DidYouMean("disk_uniform", disks) ==
        "; did you mean \"uniform_disk_polar\" or \"uniform_disk_concentric\"?");
  CHECK(DidYouMean("concentrik_disk", disks) == "; did you mean \"uniform_disk_concentric\"?");
  CHECK(DidYouMean("disk_square", disks).empty());  // every word, not some
  CHECK(EditDistance("kitten", "sitting") == 3);
  CHECK(EditDistance("ab", "ba") == 1);
}

}  // namespace warpreel
