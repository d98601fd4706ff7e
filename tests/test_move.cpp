// Moves between stages: the roll and press from the square onto the hemisphere and the sphere
// starts at the square and ends at the target, is continuous, rolls the sheet onto a cylinder
// and presses each point along its horizontal line.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "math/error.h"
#include "render/move.h"
#include "render/stage_points.h"
#include "scene/load.h"

using namespace warpreel;

namespace {

/// A square stage moving onto target by the roll and press, as a scene loads it, with points
/// that include the edges and corners of the square (u = 0, u just below 1, the seam at phi = 0).
Scene RollScene(const std::string& target, const std::string& move = "roll_press",
                bool grid = false) {
  std::string u = "[";
  if (grid) {
    // A grid 0.1 apart, away from the pole that some targets squeeze
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 10; ++j) u += fmt::format("[{}, {}], ", 0.05 + 0.1 * i, 0.05 + 0.1 * j);
  } else {
    for (double u1 : {0.0, 0.3, 0.5, 0.9999999999999999})
      for (double u2 : {0.0, 1e-9, 0.25, 0.5, 0.75, 1 - 1e-9, 0.9999999999999999})
        u += fmt::format("[{}, {}], ", u1, u2);
    for (int i = 0; i < 200; ++i)
      u += fmt::format("[{}, {}], ", std::fmod(i * 0.618034, 1.0), std::fmod(i * 0.754878, 1.0));
  }
  u += "]";
  return ParseScene("[points]\npattern = \"explicit\"\nu = " + u +
                        "\n[[stage]]\nwarp = \"square\"\n[[stage]]\nwarp = \"" + target +
                        "\"\nmove = \"" + move + "\"\n",
                    "scene.toml", "scene");
}

struct RollCase {
  Scene scene;
  std::vector<Vec3> a, b;  ///< world positions at the two stages
  std::optional<StageMove> move;
  explicit RollCase(const std::string& target, const std::string& how = "roll_press",
                    bool grid = false)
      : scene(RollScene(target, how, grid)) {
    const Stage& sa = scene.panels[0].stages[0];
    const Stage& sb = scene.panels[0].stages[1];
    StageCache cache(scene);
    Embedding ea(sa, sa.params), eb(sb, sb.params);
    for (const Vec3& x : cache.samples(0, 0)) a.push_back(ea(x));
    for (const Vec3& x : cache.samples(0, 1)) b.push_back(eb(x));
    move.emplace(sb, sb.params, ea.domain(), eb.domain());
  }
  Vec3 at(std::size_t i, double s) const { return (*move)(a[i], b[i], s); }
};

const char* kTargets[] = {"uniform_hemisphere", "uniform_sphere", "cosine_hemisphere", "ggx_ndf"};

/// Over the move, how much closer any two points come than they are at both ends (the least of
/// d(s) / min(d(0), d(1)) over pairs and s): a tangle, two points passing through each other,
/// makes it about 0.
double Closest(const RollCase& m) {
  double worst = 1e9;
  for (std::size_t i = 0; i < m.a.size(); ++i)
    for (std::size_t j = i + 1; j < m.a.size(); ++j) {
      double ends = std::min(glm::length(m.a[i] - m.a[j]), glm::length(m.b[i] - m.b[j]));
      for (int k = 1; k < 40; ++k)
        worst = std::min(worst, glm::length(m.at(i, k / 40.0) - m.at(j, k / 40.0)) / ends);
    }
  return worst;
}

}  // namespace

TEST_CASE("the roll and press starts at the square and ends at the target's positions", "[move]") {
  for (const char* target : kTargets) {
    RollCase m(target);
    INFO(target);
    for (std::size_t i = 0; i < m.a.size(); ++i) {
      CHECK(m.at(i, 0) == m.a[i]);
      CHECK(m.at(i, 1) == m.b[i]);
      // and within rounding just inside the ends, where the formulas, not the ends, are used
      CHECK(glm::length(m.at(i, 1e-12) - m.a[i]) < 1e-9);
      CHECK(glm::length(m.at(i, 1 - 1e-12) - m.b[i]) < 1e-9);
    }
  }
}

TEST_CASE("the roll and press is continuous: no point jumps at the seam or half way", "[move]") {
  for (const char* target : kTargets) {
    RollCase m(target);
    INFO(target);
    // The fastest point covers at most a few units in the half of the move it travels in, eased
    // at up to 1.875 x its mean speed: 60 units per unit of s bounds it with room, and a jump (a
    // point crossing the seam, or a switch between roll and press that does not meet) is far more
    // than 60 x 1e-4
    constexpr double kStep = 1e-4;
    double worst = 0;
    std::size_t worst_i = 0;
    double worst_s = 0;
    for (std::size_t i = 0; i < m.a.size(); ++i) {
      Vec3 prev = m.at(i, 0);
      for (int k = 1; k <= 10000; ++k) {
        double s = k * kStep;
        Vec3 p = m.at(i, s);
        double d = glm::length(p - prev);
        if (d > worst) worst = d, worst_i = i, worst_s = s;
        prev = p;
      }
    }
    INFO("point " << worst_i << " moved " << worst << " at s = " << worst_s);
    CHECK(worst < 60 * kStep);
    // Straight through the half-way switch at finer steps too
    for (std::size_t i = 0; i < m.a.size(); ++i)
      CHECK(glm::length(m.at(i, 0.5 + 1e-9) - m.at(i, 0.5 - 1e-9)) < 1e-6);
  }
}

TEST_CASE("mid-move no two points pass through each other, as they do on straight lines",
          "[move]") {
  for (const char* target : kTargets) {
    INFO(target);
    double closest = Closest(RollCase(target, "roll_press", true));
    CHECK(closest > 0.4);
  }
  // The teaser's old move: the u2 = 0.05 and 0.95 edges cross mid-move
  CHECK(Closest(RollCase("uniform_hemisphere", "straight", true)) < 0.05);
}

TEST_CASE(
    "mid-roll the sheet lies on a cylinder about the direction of the uniform that is not phi",
    "[move]") {
  struct {
    const char* target;
    int phi_u;
    bool up;
  } cases[] = {
      {"uniform_hemisphere", 2, true}, {"uniform_sphere", 2, false}, {"ggx_ndf", 1, false}};
  for (const auto& [target, phi_u, up] : cases) {
    RollCase m(target);
    INFO(target);
    RollPress roll(m.scene.panels[0].stages[1].warp->domain(), phi_u, up);
    for (double s : {0.1, 0.2, 0.3, 0.4, 0.5}) {
      double a = RollPress::RollOf(s);
      Cylinder c = roll.cylinder(a);
      INFO("s = " << s << ", roll " << a);
      // The radius is the sheet's width over the angle it has curled through
      CHECK(c.radius == Approx((2 + (2 * M_PI - 2) * a) / (2 * M_PI * a)));
      for (std::size_t i = 0; i < m.a.size(); ++i) {
        Vec3 p = m.at(i, s) - c.point;
        Vec3 radial = p - c.axis * glm::dot(p, c.axis);
        CHECK(glm::length(radial) == Approx(c.radius).epsilon(1e-9));
      }
    }
    // At half way it is the unit cylinder about z, at the point's phi and its cylinder height
    for (std::size_t i = 0; i < m.a.size(); ++i) {
      Vec3 p = m.at(i, 0.5);
      CHECK(std::hypot(p.x, p.y) == Approx(1).epsilon(1e-12));
      CHECK(p.z == Approx(roll.height(m.a[i])).margin(1e-12));
    }
  }
}

TEST_CASE("the press keeps each point's phi and, for uniform z, its z", "[move]") {
  for (const char* target : kTargets) {
    RollCase m(target);
    INFO(target);
    bool uniform = std::string(target).rfind("uniform", 0) == 0;
    for (double s : {0.5, 0.6, 0.75, 0.9, 0.99})
      for (std::size_t i = 0; i < m.a.size(); ++i) {
        Vec3 p = m.at(i, s), b = m.b[i];
        INFO("s = " << s << ", point " << i << " at " << p.x << ", " << p.y << ", " << p.z);
        if (std::hypot(b.x, b.y) > 1e-9)
          CHECK(std::remainder(std::atan2(p.y, p.x) - std::atan2(b.y, b.x), 2 * M_PI) ==
                Approx(0).margin(1e-9));
        if (uniform) CHECK(p.z == Approx(b.z).margin(1e-12));
        // inward along the line: between the target's radius and the cylinder's
        CHECK(std::hypot(p.x, p.y) <= 1 + 1e-12);
        CHECK(std::hypot(p.x, p.y) >= std::hypot(b.x, b.y) - 1e-12);
      }
  }
}

TEST_CASE("the roll and press is only for a square onto a hemisphere or sphere", "[move][scene]") {
  auto error = [](const std::string& text) {
    try {
      ParseScene(text, "scene.toml", "scene");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(error("[[stage]]\nwarp = \"square\"\n[[stage]]\nwarp = \"uniform_disk_polar\"\nmove = "
              "\"roll_press\"\n") ==
        "scene.toml:5:8: move = \"roll_press\" rolls a square onto a hemisphere or sphere, not "
        "square onto uniform_disk_polar");
  CHECK_THAT(error("[[stage]]\nwarp = \"square\"\nmove = \"roll_press\"\n"),
             Catch::StartsWith("scene.toml:3:8: the first stage has no move into it"));
  CHECK(error("[[stage]]\nwarp = \"square\"\n[[stage]]\nwarp = \"uniform_sphere\"\nmove = "
              "\"roll\"\n") ==
        "scene.toml:5:8: unknown move \"roll\"; did you mean \"roll_press\"?");
  Scene ok = RollScene("uniform_sphere");
  CHECK(ok.panels[0].stages[1].move == Move::RollPress);
  CHECK(ok.panels[0].stages[0].move == Move::Straight);
}

TEST_CASE("a point whose target lies across the seam from it goes the short way round", "[move]") {
  // A target whose phi is not 2 pi u2 (a scene's own warp may offset it): from u2 = 0.99 to
  // phi = 0.01 turns is 0.02 turns forward across the seam at phi = 0, and the point stays near
  // the one going to 0.99 turns; the long way round would take it across the whole sheet
  RollPress roll(Domain::Hemisphere, 2, true);
  const Vec3 wa(0.2, 0.98, 0);  // u1 = 0.6, u2 = 0.99
  auto target = [](double turns) {
    double r = std::sqrt(1 - 0.36), phi = 2 * M_PI * turns;
    return Vec3(r * std::cos(phi), r * std::sin(phi), 0.6);
  };
  double apart = 0;
  for (int k = 0; k <= 1000; ++k)
    apart = std::max(apart, glm::length(roll(wa, target(0.01), k / 1000.0) -
                                        roll(wa, target(0.99), k / 1000.0)));
  // (0.126 apart on the cylinder, 0.02 turns of the unit circle; the long way, 2.3)
  CHECK(apart < 0.2);
  CHECK(roll(wa, target(0.01), 1) == target(0.01));
}
