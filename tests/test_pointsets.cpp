// Point sets: deterministic from their seed, inside [0,1), stratified where they claim to be.
#include <catch2/catch.hpp>

#include <set>

#include "math/pointsets.h"

using namespace warpreel;

TEST_CASE("every pattern stays in the unit interval and repeats for the same seed", "[points]") {
  for (Pattern p : {Pattern::Grid, Pattern::Jittered, Pattern::Independent, Pattern::Halton, Pattern::Sobol}) {
    PointSet a = GeneratePoints(p, 1000, 4, 7), b = GeneratePoints(p, 1000, 4, 7);
    REQUIRE(a.size() == 1000);
    CHECK(a.u == b.u);
    for (double x : a.u) {
      CHECK(x >= 0.0);
      CHECK(x < 1.0);
    }
  }
  CHECK(GeneratePoints(Pattern::Independent, 10, 2, 1).u != GeneratePoints(Pattern::Independent, 10, 2, 2).u);
}

TEST_CASE("jittered points fill each cell of the grid exactly once", "[points]") {
  int n = 16;
  PointSet set = GeneratePoints(Pattern::Jittered, n * n, 4, 3);
  for (int pair = 0; pair < 2; ++pair) {
    std::set<int> cells;
    for (int i = 0; i < set.size(); ++i)
      cells.insert(static_cast<int>(set.point(i)[2 * pair] * n) + n * static_cast<int>(set.point(i)[2 * pair + 1] * n));
    CHECK(cells.size() == static_cast<std::size_t>(n * n));
  }
}

TEST_CASE("sobol's first points are the (0,2)-sequence in base 2", "[points]") {
  PointSet set = GeneratePoints(Pattern::Sobol, 4, 2, 0);
  CHECK(set.point(0)[0] == 0.0);
  CHECK(set.point(1)[0] == 0.5);
  CHECK(set.point(1)[1] == 0.5);
  CHECK(set.point(2)[0] == 0.25);
  CHECK(set.point(2)[1] == 0.75);
  CHECK(set.point(3)[0] == 0.75);
  CHECK(set.point(3)[1] == 0.25);
}
