// A scene's own warps: formulas that sample like built-ins, their derived density, the pointwise
// test of their pdf against their map, and a message with a position for every mistake.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "anim/timeline.h"
#include "math/error.h"
#include "render/compose.h"
#include "render/stage_points.h"
#include "render/svg.h"
#include "scene/load.h"
#include "stats/jacobian.h"
#include "stats/pointwise.h"
#include "warps/hemisphere.h"

using namespace warpreel;

namespace {

// Line 7 of the text is the let line; its first formula's first character is at column 9
const std::string kCone = R"TOML(
[points]
count = 64

[[warp]]
name = "cone"
domain = "sphere"
params = { cos_max = { value = 0.5, min = -1.0, max = 0.999 } }
let = ["h = 1 - u1*(1 - cos_max)", "phi = 2*pi*u2", "r = sqrt(max(0, 1 - h*h))"]
sample = ["r*cos(phi)", "r*sin(phi)", "h"]
pdf = "z >= cos_max ? 1/(2*pi*(1 - cos_max)) : 0"
inverse = ["(1 - z)/(1 - cos_max)", "fract(atan2(y, x)/(2*pi))"]

[[stage]]
warp = "cone"
cos_max = { keys = [[0, 0.9], [1, -1.0]] }
)TOML";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseScene(text, "scene.toml", "scene");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

/// A scene whose one warp is `body` (name, domain, sample, ...) on the square's stage.
std::string WithWarp(const std::string& body) {
  return "[[warp]]\nname = \"mine\"\n" + body + "\n[[stage]]\nwarp = \"mine\"\n";
}

const Warp& OwnWarp(const Scene& scene) {
  return *scene.warps.at(0);
}

}  // namespace

TEST_CASE("a scene's cone warp samples, inverts and has the density of its formulas", "[formula]") {
  Scene scene = ParseScene(kCone, "cone.toml", "cone");
  const Warp& w = OwnWarp(scene);
  REQUIRE(scene.panels[0].stages[0].warp == &w);
  CHECK(w.domain() == Domain::Sphere);
  CHECK(w.dimension() == 2);
  REQUIRE(w.params().size() == 1);
  CHECK(w.params()[0].name == "cos_max");
  CHECK(w.params()[0].min == -1.0);
  WarpParams p = w.defaults();
  CHECK(*p.Scalar("cos_max") == 0.5);
  for (double u1 : {0.0, 0.1, 0.5, 0.93})
    for (double u2 : {0.0, 0.3, 0.77}) {
      double u[4] = {u1, u2, 0, 0};
      Vec3 x = w.sample(std::span<const double>(u, 4), p);
      double h = 1 - u1 * 0.5, r = std::sqrt(1 - h * h), phi = 2 * Pi<double> * u2;
      INFO("u = " << u1 << ", " << u2);
      CHECK(x.x == Approx(r * std::cos(phi)).margin(1e-15));
      CHECK(x.y == Approx(r * std::sin(phi)).margin(1e-15));
      CHECK(x.z == Approx(h).margin(1e-15));
      CHECK(w.pdf(x, p) == Approx(1 / Pi<double>));
      auto back = w.invert(x, p);
      REQUIRE(back);
      CHECK((*back)[0] == Approx(u1).margin(1e-12));
      if (u1 > 0) CHECK((*back)[1] == Approx(u2).margin(1e-12));
      MapDensity m = DensityFromMap(w, p, std::span<const double>(u, 4));
      CHECK_FALSE(m.exact);
      if (u1 > 0.05) CHECK(m.density == Approx(1 / Pi<double>).epsilon(1e-6));
    }
  // The keyframed parameter reaches the warp through the timeline like a built-in's
  WarpParams late = ParamsAt(scene.panels[0].stages[0], 1.0);
  CHECK(*late.Scalar("cos_max") == -1.0);
}

TEST_CASE("the pointwise test: 1 for a right pdf, k for a k-to-1 map, else where it is worst",
          "[formula]") {
  Scene cone = ParseScene(kCone, "cone.toml", "cone");
  PointwiseResult right = PointwiseTest(OwnWarp(cone), OwnWarp(cone).defaults(), 24, 512);
  CHECK(right.agrees);
  CHECK(right.multiplicity == 1);
  Scene wrong = ParseScene(Replace(kCone, "1/(2*pi*(1 - cos_max))", "1/(4*pi*(1 - cos_max))"),
                           "cone.toml", "cone");
  PointwiseResult off = PointwiseTest(OwnWarp(wrong), OwnWarp(wrong).defaults(), 24, 512);
  CHECK_FALSE(off.agrees);
  CHECK(off.max_ratio == Approx(0.5).epsilon(1e-4));
  CHECK_THAT(off.verdict, Catch::Contains("does not match"));

  // The fold-over written as a formula on the unit triangle (0,0), (1,0), (0,1): 2-to-1
  const std::string fold = WithWarp(R"TOML(domain = "square"
let = ["f = u1 + u2 > 1"]
sample = ["f ? 1 - u1 : u1", "f ? 1 - u2 : u2"]
pdf = "x + y <= 1 ? 2 : 0")TOML");
  Scene folded = ParseScene(fold, "fold.toml", "fold");
  PointwiseResult two = PointwiseTest(OwnWarp(folded), OwnWarp(folded).defaults(), 24, 512);
  CHECK(two.agrees);
  CHECK(two.multiplicity == 2);
  // On the fold's diagonal the differences straddle the branch: flagged, not trusted
  double on_diagonal[4] = {0.5, 0.5 - 1e-7, 0, 0};
  MapDensity straddling =
      DensityFromMap(OwnWarp(folded), OwnWarp(folded).defaults(), {on_diagonal, 4});
  CHECK(straddling.straddles);
  CHECK(std::isnan(straddling.density));

  // The naive barycentric map of the seed, on the same triangle: its density is not 1/A
  const std::string naive = WithWarp(R"TOML(domain = "square"
sample = ["u2*(1 - u1)", "(1 - u1)*(1 - u2)"]
pdf = "x + y <= 1 ? 2 : 0")TOML");
  Scene n = ParseScene(naive, "naive.toml", "naive");
  PointwiseResult clump = PointwiseTest(OwnWarp(n), OwnWarp(n).defaults(), 24, 512);
  CHECK_FALSE(clump.agrees);
}

TEST_CASE("every mistake in a [[warp]] is an error at its file:line:col", "[formula]") {
  // An unknown name, at the column where it starts inside the formula, with a suggestion
  CHECK_THAT(
      ErrorOf(Replace(kCone, "phi = 2*pi*u2", "phi = 2*pi*u2 + phj")),
      Catch::StartsWith("scene.toml:9:53: let \"phi\" of warp \"cone\": unknown name \"phj\""));
  CHECK_THAT(
      ErrorOf(Replace(kCone, "\"r*sin(phi)\"", "\"r*sin(phii)\"")),
      Catch::StartsWith("scene.toml:10:32: sample y of warp \"cone\": unknown name \"phii\"; "
                        "did you mean \"phi\"?"));
  // The pdf is a function of x, y, z
  CHECK_THAT(ErrorOf(Replace(kCone, "z >= cos_max ?", "u1 >= cos_max ?")),
             Catch::Contains("scene.toml:11:8: pdf of warp \"cone\": unknown name \"u1\"; a pdf "
                             "or an inverse reads x, y, z"));
  // An unknown function, at its name
  CHECK_THAT(
      ErrorOf(Replace(kCone, "\"r*cos(phi)\"", "\"r*coss(phi)\"")),
      Catch::StartsWith("scene.toml:10:14: sample x of warp \"cone\": unknown function \"coss\"; "
                        "did you mean \"cos\""));
  // A syntax error, where the parser stopped
  CHECK_THAT(ErrorOf(Replace(kCone, "\"r*cos(phi)\"", "\"r*(cos(phi)\"")),
             Catch::StartsWith("scene.toml:10:") && Catch::Contains("sample x") &&
                 Catch::Contains("parenthesis"));
  // Lets in order, and not on a taken name
  CHECK_THAT(
      ErrorOf(Replace(kCone, "\"h = 1 - u1*(1 - cos_max)\", \"phi = 2*pi*u2\"",
                      "\"phi = 2*pi*u2 + h\", \"h = 1 - u1*(1 - cos_max)\"")),
      Catch::StartsWith("scene.toml:9:25:") && Catch::Contains("reads \"h\" before its let"));
  CHECK_THAT(ErrorOf(Replace(kCone, "\"phi = 2*pi*u2\"", "\"x = 2*pi*u2\"")),
             Catch::Contains("let \"x\" of warp \"cone\" reuses a name"));
  CHECK_THAT(ErrorOf(Replace(kCone, "\"phi = 2*pi*u2\"", "\"cos_max = 2*pi*u2\"")),
             Catch::Contains("reuses a name"));
  // As many sample formulas as the domain has coordinates
  CHECK_THAT(
      ErrorOf(Replace(kCone, ", \"h\"]", "]")),
      Catch::StartsWith("scene.toml:5:1:") && Catch::Contains("sample needs 3 formulas, not 2"));
  // Parameter ranges, given and keyframed
  CHECK_THAT(ErrorOf(Replace(kCone, "value = 0.5,", "value = 1.5,")),
             Catch::Contains("cos_max = 1.5 lies outside its range [-1, 0.999]"));
  CHECK_THAT(ErrorOf(Replace(kCone, "[1, -1.0]", "[1, -2.0]")), Catch::Contains("cos_max"));
  // Too long, too many
  CHECK_THAT(
      ErrorOf(Replace(kCone, "\"r*cos(phi)\"", "\"r*cos(phi)" + std::string(5000, ' ') + "\"")),
      Catch::Contains("bytes long; at most 4096"));
  std::string lets = "let = [";
  for (int i = 0; i < 65; ++i)
    lets += (i ? ", " : "") + std::string("\"a") + std::to_string(i) + " = u1\"";
  CHECK_THAT(ErrorOf(WithWarp("domain = \"square\"\n" + lets + "]\nsample = [\"u1\", \"u2\"]")),
             Catch::Contains("65 let bindings; at most 64"));
  // Found by fuzz_scene: muparser's own limits were its own exception, past every handler
  CHECK_THAT(
      ErrorOf(Replace(kCone, "\"phi = 2*pi*u2\"", "\"p" + std::string(104, 'u') + " = 2*pi*u2\"")),
      Catch::Contains("let name \"puuuuuuuuuuuuuuu...\" of warp \"cone\" is 105 characters "
                      "long; at most 64"));
  CHECK_THAT(ErrorOf(Replace(kCone, "\"phi = 2*pi*u2\"", "\"_pi = 2*pi*u2\"")),
             Catch::Contains("let \"_pi\" of warp \"cone\" reuses a name"));
  std::string long_lets = "let = [";
  for (int i = 0; i < 6; ++i)
    long_lets += (i ? ", " : "") + std::string("\"a") + std::to_string(i) + " = u1" +
                 std::string(4000, ' ') + "\"";
  CHECK_THAT(
      ErrorOf(WithWarp("domain = \"square\"\n" + long_lets + "]\nsample = [\"u1\", \"u2\"]")),
      Catch::StartsWith("scene.toml:1:1: warp \"mine\": its formulas together are refused") &&
          Catch::Contains("too long"));
  // Found by fuzz_scene: "u3,(1 - u1)" is a list of two values to muparser, which threw its
  // own exception when the map was first evaluated
  CHECK_THAT(ErrorOf(Replace(kCone, "\"r*cos(phi)\"", "\"r*cos(phi), u3\"")),
             Catch::StartsWith("scene.toml:10:22: sample x of warp \"cone\": is 2 values "
                               "separated by commas; a formula is one value"));
  CHECK_THAT(ErrorOf(WithWarp("domain = \"square\"\nsample = [\"u3,(1 - u1)\", \"u2\"]")),
             Catch::Contains("sample x of warp \"mine\": is 2 values separated by commas"));
  CHECK_THAT(ErrorOf(Replace(kCone, "z >= cos_max ?", "z, z >= cos_max ?")),
             Catch::Contains("pdf of warp \"cone\": is 2 values"));
  // A root of a negative somewhere in u: found when sampling, with the u and the let behind it
  CHECK_THAT(ErrorOf(Replace(kCone, "sqrt(max(0, 1 - h*h))", "sqrt(0.5 - h*h)")),
             Catch::Contains("sample x = r*cos(phi)") && Catch::Contains("is NaN at u = (0, 0)") &&
                 Catch::Contains("let r = sqrt(0.5 - h*h) is NaN"));
  CHECK_THAT(ErrorOf(WithWarp("domain = \"plane\"\nsample = [\"u1/(u2 - 0.5)\", \"u2\"]")),
             Catch::Contains("sample x = u1/(u2 - 0.5) (scene.toml:4:12) is NaN at u = (0, 0.5)"));
  // Off the domain: not of unit length on the sphere, below the horizon on the hemisphere
  CHECK_THAT(ErrorOf(Replace(kCone, "\"h\"]", "\"2*h\"]")),
             Catch::Contains("is not on the sphere") && Catch::Contains("not of unit length"));
  CHECK_THAT(ErrorOf(WithWarp("domain = \"hemisphere\"\nsample = [\"0\", \"0\", \"-1\"]")),
             Catch::Contains("below the horizon"));
  // Names: an unknown domain, a built-in's name, a warp twice
  CHECK_THAT(ErrorOf(Replace(kCone, "domain = \"sphere\"", "domain = \"spere\"")),
             Catch::Contains("unknown domain \"spere\"; did you mean \"sphere\"?"));
  CHECK_THAT(ErrorOf(Replace(kCone, "name = \"cone\"", "name = \"square\"")),
             Catch::Contains("is a built-in warp's name"));
  CHECK_THAT(ErrorOf(Replace(kCone, "warp = \"cone\"", "warp = \"coen\"")),
             Catch::Contains("unknown warp \"coen\"; did you mean \"cone\"?"));
}

TEST_CASE("colour by density: each point's derived density relative to uniform", "[formula]") {
  Scene scene = LoadScene("triangle_formulas");
  REQUIRE(scene.view.color_density);
  StageCache cache(scene);
  const PointSet& points = cache.points();
  // The corrected map is uniform on its triangle, half the square: twice the square's density
  const std::vector<double>& fixed = cache.densities(1, 1);
  const std::vector<double>& naive = cache.densities(0, 1);
  double lo = 1e300, hi = 0;
  for (int i = 0; i < points.size(); ++i) {
    CHECK(fixed[i] == Approx(2).epsilon(1e-4));
    lo = std::min(lo, naive[i]), hi = std::max(hi, naive[i]);
    // The naive map's density is 1/(1 - u1): crowded where u1 -> 1, near the vertex p
    CHECK(naive[i] == Approx(1 / (1 - points.point(i)[0])).epsilon(1e-4));
  }
  CHECK(lo < 1.01);
  CHECK(hi > 30);
  // The cosine map crowds the pole: cos(theta)/pi against the uniform 1/(2 pi)
  Scene teaser = LoadScene("cosine_hemisphere");
  StageCache tc(teaser);
  const std::vector<Vec3>& w = tc.samples(0, 2);
  const std::vector<double>& d = tc.densities(0, 2);
  for (int i = 0; i < tc.points().size(); ++i) CHECK(d[i] == Approx(2 * w[i].z).epsilon(1e-9));
  CHECK_THAT(ErrorOf(kCone + "\n[view]\ncolor = \"densty\"\n"),
             Catch::Contains("color is \"u\"") && Catch::Contains("not \"densty\""));
}

TEST_CASE("a warped grid's cells are shaded by their density, in the raster and in SVG",
          "[formula]") {
  Scene scene = LoadScene("triangle_formulas");
  REQUIRE(scene.view.grid_lines);
  StageCache cache(scene);
  Composer composer(cache, 854, 480);
  for (int panel : {0, 1}) {
    DrawList list = composer.still(panel, 1);
    std::vector<Rgba> fills;
    for (const DrawItem& item : list.items)
      if (const auto* line = std::get_if<Polyline>(&item); line && HasFill(*line))
        fills.push_back(line->fill);
    INFO("panel " << panel);
    REQUIRE(fills.size() ==
            static_cast<std::size_t>(scene.view.grid_resolution * scene.view.grid_resolution));
    // ColorOfDensity's lightness grows with density: the naive map's cells run from crowded to
    // sparse, the corrected map's are all alike
    auto light = [](const Rgba& c) { return c.r + c.g + c.b; };
    auto [lo, hi] =
        std::minmax_element(fills.begin(), fills.end(),
                            [&](const Rgba& a, const Rgba& b) { return light(a) < light(b); });
    if (panel == 0)
      CHECK(light(*hi) - light(*lo) > 0.5f);
    else
      CHECK(light(*hi) - light(*lo) < 1e-3f);
    // Both backends draw the fill: pixels of a cell's colour, and a filled SVG polygon
    CHECK_THAT(ToSvg(list), Catch::Contains("<polygon points=") && Catch::Contains("fill-opacity"));
  }
}
