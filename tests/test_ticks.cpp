// Chart axes: ticks at 1-2-5 steps, labelled with the step's decimals.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "render/ticks.h"

using namespace warpreel;

namespace {

std::vector<std::string> Labels(double lo, double hi) {
  std::vector<std::string> out;
  for (const AxisTick& t : NiceTicks(lo, hi)) out.push_back(t.text);
  return out;
}

using Strings = std::vector<std::string>;

}  // namespace

TEST_CASE("ticks fall on round numbers with the decimals their step needs", "[chart]") {
  // The chart that showed -1.2, 0.565, 2.33, 4.1, 5.87
  CHECK(Labels(-1.2, 5.87) == Strings{"-1", "0", "1", "2", "3", "4", "5"});
  CHECK(Labels(0, 0.0123) ==
        Strings{"0.000", "0.002", "0.004", "0.006", "0.008", "0.010", "0.012"});
  CHECK(Labels(0, 1) == Strings{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"});
  CHECK(Labels(0.9, 3.1) == Strings{"1.0", "1.5", "2.0", "2.5", "3.0"});
  CHECK(Labels(-5.87, -1.2) == Strings{"-5", "-4", "-3", "-2"});
  CHECK(Labels(-0.31, 0.29) == Strings{"-0.3", "-0.2", "-0.1", "0.0", "0.1", "0.2"});
  CHECK(Labels(1200, 6100) == Strings{"2000", "3000", "4000", "5000", "6000"});
  CHECK(Labels(1e-7, 5e-7) ==
        Strings{"0.0000001", "0.0000002", "0.0000003", "0.0000004", "0.0000005"});
  // Reversed ends are the same range
  CHECK(Labels(5.87, -1.2) == Labels(-1.2, 5.87));
}

TEST_CASE("every tick lies in the range, 3 to 8 of them, on a multiple of a 1-2-5 step",
          "[chart]") {
  // (4 to 7 where a 1-2-5 step gives that: [0, 14.5] has 8 at steps of 2 and 3 at 5, and gets 3)
  CHECK(Labels(0, 14.5) == Strings{"0", "5", "10"});
  // Ranges of every scale and position
  for (double lo : {-37.0, -2.5, -0.013, 0.0, 0.004, 1.0, 99.0})
    for (double width : {1e-3, 0.0123, 0.7, 1.0, 3.3, 7.07, 14.5, 99.0, 2.2e4, 3e7}) {
      double hi = lo + width;
      std::vector<AxisTick> ticks = NiceTicks(lo, hi);
      INFO("[" << lo << ", " << hi << "]: " << ticks.size() << " ticks");
      REQUIRE(ticks.size() >= 3);
      CHECK(ticks.size() <= 8);
      // The step as the ticks give it, and the 1-2-5 number it must be
      double spacing =
          (ticks.back().value - ticks[0].value) / static_cast<double>(ticks.size() - 1);
      double power = std::pow(10.0, std::floor(std::log10(spacing) + 1e-6));
      double mantissa = std::round(spacing / power), step = mantissa * power;
      CHECK((mantissa == 1 || mantissa == 2 || mantissa == 5));
      CHECK(spacing == Approx(step).epsilon(1e-9));
      for (const AxisTick& t : ticks) {
        CHECK(t.value >= lo - 1e-9 * width);
        CHECK(t.value <= hi + 1e-9 * width);
        CHECK(std::abs(t.value / step - std::round(t.value / step)) < 1e-6);
        CHECK(std::stod(t.text) == Approx(t.value).epsilon(1e-12).margin(step * 1e-6));
        if (t.text[0] == '-') CHECK(std::stod(t.text) < 0);  // never -0 nor -0.0
        // The step's decimals, no more: 0.5 -> "0.5", 0.02 -> "0.02", 5 -> "5"
        std::size_t dot = t.text.find('.');
        int decimals = dot == std::string::npos ? 0 : static_cast<int>(t.text.size() - dot - 1);
        CHECK(decimals == std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-6))));
      }
    }
}

TEST_CASE("a range of one value has one tick; a range that is not finite has none", "[chart]") {
  CHECK(Labels(2, 2) == Strings{"2"});
  CHECK(Labels(-0.0, 0.0) == Strings{"0"});
  CHECK(Labels(0.25, 0.25) == Strings{"0.25"});
  CHECK(Labels(0, INFINITY).empty());
  CHECK(Labels(NAN, 1).empty());
}
