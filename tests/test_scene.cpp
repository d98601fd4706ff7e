// Scene files: what loads, and the messages for what does not.
#include <catch2/catch.hpp>

#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "math/error.h"
#include "render/compose.h"
#include "scene/builtin.h"
#include "scene/load.h"

using namespace warpreel;

namespace {

std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    ParseScene(text, "scene.toml", "scene", sets);
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

const char* kTwoStages = R"(
[points]
count = 64

[[stage]]
warp = "square"

[[stage]]
warp = "cosine_hemisphere"
hold = 2
)";

}  // namespace

TEST_CASE("a short scene gets every default", "[scene]") {
  Scene scene = ParseScene(kTwoStages, "scene.toml", "scene");
  REQUIRE(scene.panels.size() == 1);
  REQUIRE(scene.panels[0].stages.size() == 2);
  CHECK(scene.count == 64);
  CHECK(scene.pattern == Pattern::Jittered);
  CHECK(scene.dimension == 2);
  CHECK(scene.panels[0].stages[0].label == "square");
  CHECK(scene.panels[0].stages[1].hold == 2.0);
  CHECK(scene.panels[0].stages[1].transition == 1.5);
}

TEST_CASE("a misspelled warp names its line and column and the nearest warp", "[scene]") {
  std::string text = "[[stage]]\nwarp = \"square\"\n\n[[stage]]\nwarp = \"cosine_hemisphre\"\n";
  std::string error = ErrorOf(text);
  CHECK(error ==
        "scene.toml:5:8: unknown warp \"cosine_hemisphre\"; did you mean \"cosine_hemisphere\"?");
}

TEST_CASE("unknown keys, wrong types and bad values are located", "[scene]") {
  CHECK_THAT(
      ErrorOf("[points]\ncont = 5\n[[stage]]\nwarp = \"square\"\n"),
      Catch::Matches(
          "scene.toml:2:1: unknown key \"cont\" in \\[points\\]; did you mean \"count\"\\?"));
  CHECK_THAT(ErrorOf("[points]\ncount = \"many\"\n[[stage]]\nwarp = \"square\"\n"),
             Catch::StartsWith("scene.toml:2:9: count must be an integer, not a string"));
  CHECK_THAT(ErrorOf("[points]\ncount = 0\n[[stage]]\nwarp = \"square\"\n"),
             Catch::StartsWith("scene.toml:2:9: count must be at least 1"));
  CHECK_THAT(ErrorOf("[points]\ncount = 1000000000\n[[stage]]\nwarp = \"square\"\n"),
             Catch::StartsWith("scene.toml:2:9: count = 1000000000 is more than"));
  CHECK_THAT(ErrorOf("[[stage]]\nwarp = \"square\"\nhold = -1\n"),
             Catch::StartsWith("scene.toml:3:8: hold must be >= 0 seconds"));
  CHECK_THAT(ErrorOf("[[stage]]\nwarp = \"square\"\nholdd = 1\n"),
             Catch::Contains("unknown key \"holdd\" in a square stage; did you mean \"hold\"?"));
  CHECK_THAT(ErrorOf("[[stage]]\nwarp = \"square\"\nalpha_x = 1\n"),
             Catch::Contains("unknown key \"alpha_x\""));
}

TEST_CASE("malformed, empty and binary files are refused with a location", "[scene]") {
  CHECK_THAT(ErrorOf("[[stage]\nwarp = 1\n"), Catch::StartsWith("scene.toml:1:"));
  CHECK_THAT(ErrorOf(""), Catch::Contains("the scene has no [[stage]]"));
  CHECK_THAT(ErrorOf(std::string("\x7f"
                                 "ELF\0\0\x01",
                                 7)),
             Catch::Contains("binary file"));
  CHECK_THAT(ErrorOf("title = \"\xff\xfe\"\n[[stage]]\nwarp = \"square\"\n"),
             Catch::StartsWith("scene.toml:1:"));
  CHECK_THAT(ErrorOf("stage = []\n"), Catch::Contains("the stage list is empty"));
}

TEST_CASE("overrides by --set follow the TOML path and get the same checks", "[scene]") {
  Scene scene = ParseScene(kTwoStages, "scene.toml", "scene",
                           {"points.count=100", "stage.2.hold=0.5", "view.scale=2"});
  CHECK(scene.count == 100);
  CHECK(scene.panels[0].stages[1].hold == 0.5);
  CHECK(scene.view.scale == 2.0);
  CHECK_THAT(ErrorOf(kTwoStages, {"stage.9.hold=1"}), Catch::Contains("there is no stage.9"));
  CHECK_THAT(ErrorOf(kTwoStages, {"points.count=-3"}),
             Catch::StartsWith("--set points.count=-3: count must be at least 1"));
  CHECK_THAT(ErrorOf(kTwoStages, {"points.cuont=3"}), Catch::Contains("did you mean \"count\""));
  CHECK_THAT(ErrorOf(kTwoStages, {"stage.2.warp=cosine_hemisphre"}),
             Catch::Contains("did you mean \"cosine_hemisphere\""));
  CHECK_THAT(ErrorOf(kTwoStages, {"nonsense"}), Catch::Contains("expected KEY=VALUE"));
}

TEST_CASE("every text drawn in a frame is at most 4 KiB, checked by the loader", "[scene]") {
  const std::string fits(kMaxTextBytes, 'x'), over(kMaxTextBytes + 1, 'x');
  const std::string stage = "[[stage]]\nwarp = \"square\"\n";
  Scene ok = ParseScene("title = \"" + fits + "\"\n" + stage + "label = \"" + fits + "\"\n",
                        "scene.toml", "scene");
  CHECK(ok.title.size() == kMaxTextBytes);
  CHECK(ok.panels[0].stages[0].label.size() == kMaxTextBytes);
  CHECK(ErrorOf("title = \"" + over + "\"\n" + stage) ==
        "scene.toml:1:9: title is 4097 bytes long; a title may have at most 4096 (4 KiB)");
  CHECK(ErrorOf(stage + "label = '" + over + "'\n") ==
        "scene.toml:3:9: label is 4097 bytes long; a label may have at most 4096 (4 KiB)");
  // Bytes, not characters: 2049 two-byte θ are 4098 bytes
  std::string thetas;
  for (int i = 0; i < 2049; ++i) thetas += "θ";
  CHECK_THAT(ErrorOf(stage + "label = \"" + thetas + "\"\n"),
             Catch::StartsWith("scene.toml:3:9: label is 4098 bytes long"));
  CHECK_THAT(ErrorOf("[[panel]]\ntitle = \"" + over + "\"\n[[panel.stage]]\nwarp = \"square\"\n"),
             Catch::StartsWith("scene.toml:2:9: title is 4097 bytes long"));
  const std::string chart =
      "[[panel]]\nkind = \"histogram\"\nwarp = \"uniform_hemisphere\"\nintegrand = \"sky\"\n";
  CHECK_THAT(ErrorOf(chart + "title = \"" + over + "\"\n"),
             Catch::StartsWith("scene.toml:5:9: title is 4097 bytes long"));
  CHECK_THAT(ErrorOf(chart + "label = \"" + over + "\"\n"),
             Catch::StartsWith("scene.toml:5:9: label is 4097 bytes long"));
  // --set reaches the same check
  // (the message quotes the start of the value, not all of it)
  CHECK(ErrorOf(kTwoStages, {"stage.1.label=\"" + over + "\""}) ==
        "--set stage.1.label=\"" + std::string(45, 'x') +
            "... (4113 bytes): label is 4097 bytes long; a label may have at most 4096 (4 KiB)");
  CHECK_THAT(ErrorOf(kTwoStages, {"title=\"" + over + "\""}),
             Catch::Contains("title is 4097 bytes long"));
  // A 20 MB label (a scene file may be 64 MB) is refused when the scene is read, before toml++
  // parses it: any string of more than 64 KiB as written, quoted in any of TOML's four ways
  std::string huge(20u << 20, 'x');
  CHECK(ErrorOf(stage + "label = \"" + huge + "\"\n") ==
        "scene.toml:3:9: a string of 20971520 bytes; a title, label or caption may have at most "
        "4096 (4 KiB)");
  CHECK_THAT(ErrorOf("title = '''" + huge + "'''\n" + stage),
             Catch::StartsWith("scene.toml:1:9: a string of 20971520 bytes"));
  CHECK_THAT(ErrorOf(stage + "label = \"\"\"\n" + std::string(65537, 'x') + "\"\"\"\n"),
             Catch::StartsWith("scene.toml:3:9: a string of 65538 bytes"));
  CHECK_THAT(ErrorOf(stage + "label = '" + std::string(65537, 'x') + "'\n"),
             Catch::StartsWith("scene.toml:3:9: a string of 65537 bytes"));
  // Up to 64 KiB, the loader's own message
  CHECK_THAT(ErrorOf(stage + "label = '" + std::string(65536, 'x') + "'\n"),
             Catch::StartsWith("scene.toml:3:9: label is 65536 bytes long"));
}

TEST_CASE("keyframes are read, checked against the warp and kept inside their stage", "[scene]") {
  const char* base = R"(
[[stage]]
warp = "square"
[[stage]]
warp = "uniform_hemisphere"
hold = 4
)";
  Scene ok = ParseScene(base, "s.toml", "s");
  CHECK(ok.panels[0].stages[1].tracks.empty());
  CHECK_THAT(ErrorOf(std::string(base) + "label = { keys = [[0, 1]] }\n"),
             Catch::Contains("label must be a string"));
}

TEST_CASE("every built-in scene loads", "[scene]") {
  REQUIRE_FALSE(BuiltinScenes().empty());
  for (const BuiltinScene& s : BuiltinScenes()) {
    INFO(s.name);
    CHECK_NOTHROW(ParseScene(s.text, std::string(s.name), std::string(s.name)));
  }
  CHECK_THAT(([] {
               try {
                 LoadScene("cosine_hemisphre");
               } catch (const UserError& e) {
                 return std::string(e.what());
               }
               return std::string();
             }()),
             Catch::Contains("did you mean \"cosine_hemisphere\""));
}

TEST_CASE("a lone panel's title is drawn above it, as beside other panels", "[scene]") {
  const auto texts = [](const std::string& file) {
    Scene scene = ParseScene(file, "scene.toml", "scene");
    StageCache cache(scene);
    Composer composer(cache, 480, 270);
    std::vector<std::pair<std::string, float>> found;
    for (const DrawItem& item : composer.frame(0.5).items)
      if (const auto* text = std::get_if<Text>(&item)) found.emplace_back(text->utf8, text->p.y);
    return found;
  };
  const std::string stage = "[[panel.stage]]\nwarp = \"square\"\nlabel = \"U\"\n";
  const auto lone = texts("[[panel]]\ntitle = \"the only panel\"\n" + stage);
  REQUIRE(lone.size() == 2);
  CHECK(lone[0].first == "the only panel");
  CHECK(lone[0].second > 0);
  CHECK(lone[0].second < 0.1f * 270);
  // and none without one
  CHECK(texts("[[panel]]\n" + stage).size() == 1);
}

TEST_CASE("highlighted points are drawn larger and white-rimmed over the others, which dim",
          "[scene]") {
  const auto batches = [](const std::string& extra) {
    Scene scene = ParseScene("[points]\ncount = 16\n[[stage]]\nwarp = \"square\"\n" + extra,
                             "scene.toml", "scene");
    StageCache cache(scene);
    Composer composer(cache, 480, 270);
    std::vector<DotBatch> found;
    for (const DrawItem& item : composer.frame(0.5).items)
      if (const auto* batch = std::get_if<DotBatch>(&item)) found.push_back(*batch);
    return found;
  };
  const std::vector<DotBatch> plain = batches("");
  REQUIRE(plain.size() == 1);
  REQUIRE(plain[0].dots.size() == 16);  // a held square: in id order
  const std::vector<DotBatch> lit = batches("[highlight]\nids = [7, 3]\nradius_scale = 2\n");
  REQUIRE(lit.size() == 2);
  REQUIRE(lit[0].dots.size() == 14);
  REQUIRE(lit[1].dots.size() == 2);
  for (const Dot& dot : lit[0].dots) CHECK(dot.color.a == Approx(0.35f));
  CHECK(lit[1].outline_color == Rgba{1, 1, 1, 0.95f});
  for (int k = 0; k < 2; ++k) {
    const Dot& dot = lit[1].dots[k];
    const Dot& was = plain[0].dots[k == 0 ? 3 : 7];
    CHECK(dot.p == was.p);
    CHECK(dot.radius == Approx(2 * was.radius));
    CHECK(dot.color == was.color);
  }
  // Without dimming the others keep their colours
  const std::vector<DotBatch> bright = batches("[highlight]\nids = [3]\ndim_others = false\n");
  REQUIRE(bright.size() == 2);
  CHECK(bright[0].dots[3].color == plain[0].dots[4].color);
}
