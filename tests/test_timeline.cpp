// The timeline: holds, transitions, easing, keyframes and frame counts.
#include <catch2/catch.hpp>

#include "anim/timeline.h"
#include "render/compose.h"
#include "scene/load.h"

using namespace warpreel;

namespace {

Scene ThreeStages() {
  return ParseScene(R"(
[[stage]]
warp = "square"
hold = 1
[[stage]]
warp = "uniform_hemisphere"
transition = 2
hold = 1
[[stage]]
warp = "cosine_hemisphere"
transition = 1
hold = 0.5
)",
                    "t.toml", "t");
}

}  // namespace

TEST_CASE("a panel lasts its first hold and every later transition and hold", "[anim]") {
  Scene scene = ThreeStages();
  Timeline timeline(scene.panels[0]);
  CHECK(timeline.duration() == Approx(1 + 2 + 1 + 1 + 0.5));
  CHECK(FrameCount(timeline.duration(), 15) == 83);  // 5.5 s at 15 fps, rounded
  CHECK(FrameCount(0, 30) == 1);
}

TEST_CASE("holds show one stage and transitions move a to b with eased s", "[anim]") {
  Scene scene = ThreeStages();
  Timeline timeline(scene.panels[0]);
  TimelineState hold = timeline.at(0.5);
  CHECK(hold.a == 0);
  CHECK(hold.b == 0);
  TimelineState mid = timeline.at(2.0);  // halfway through the 2 s move into stage 2
  CHECK(mid.a == 0);
  CHECK(mid.b == 1);
  CHECK(mid.s == Approx(0.5));
  TimelineState early = timeline.at(1.2);
  CHECK(early.s < 0.1);  // eased: slow at the start
  CHECK(early.s > 0);
  TimelineState held = timeline.at(3.5);
  CHECK(held.a == 1);
  CHECK(held.b == 1);
  TimelineState end = timeline.at(100);
  CHECK(end.b == 2);
  CHECK(end.a == 2);
}

TEST_CASE("easing is monotone and fixes its ends", "[anim]") {
  for (Easing e : {Easing::Linear, Easing::Smooth, Easing::Cubic}) {
    CHECK(Ease(e, 0) == 0);
    CHECK(Ease(e, 1) == 1);
    double last = 0;
    for (int i = 1; i <= 100; ++i) {
      double v = Ease(e, i / 100.0);
      CHECK(v >= last);
      last = v;
    }
  }
}

TEST_CASE("keyframed values hold before the first key and after the last", "[anim]") {
  ParamTrack track{"alpha_x", {{0, 0.05}, {2, 0.8}, {4, 0.05}}, Easing::Linear};
  CHECK(TrackValue(track, -1) == 0.05);
  CHECK(TrackValue(track, 1) == Approx(0.425));
  CHECK(TrackValue(track, 2) == Approx(0.8));
  CHECK(TrackValue(track, 9) == 0.05);
}

TEST_CASE("a move keeps an unchanged domain's outline whole and cross-fades a changed one",
          "[anim][render]") {
  Scene scene = ParseScene(R"(
[points]
count = 64
[[stage]]
warp = "square"
hold = 1
[[stage]]
warp = "uniform_disk_concentric"
transition = 2
hold = 1
[[stage]]
warp = "uniform_disk_polar"
transition = 2
hold = 1
)",
                           "t.toml", "t");
  StageCache cache(scene);
  Composer composer(cache, 640, 360);
  const auto lines = [&](double t) {
    std::vector<Polyline> found;
    for (const DrawItem& item : composer.frame(t).items)
      if (const auto* line = std::get_if<Polyline>(&item)) found.push_back(*line);
    return found;
  };
  const std::vector<Polyline> held = lines(3.5);  // the concentric disk's hold: one circle
  REQUIRE(held.size() == 1);
  // Square to disk, halfway: both outlines, each faded
  const std::vector<Polyline> changing = lines(2.0);
  REQUIRE(changing.size() == 2);
  CHECK(changing[0].color.a < held[0].color.a);
  CHECK(changing[1].color.a < held[0].color.a);
  // Disk to disk, halfway: the one circle, as strong as in the hold
  const std::vector<Polyline> same = lines(5.0);
  REQUIRE(same.size() == 1);
  CHECK(same[0] == held[0]);
}

TEST_CASE("frames with equal panel times are one picture: holds repeat, orbits and keys do not",
          "[anim][render]") {
  // Every built-in scene at 15 fps: each frame whose times equal the previous frame's (the
  // pipeline then feeds the previous frame again) composes to the same list
  int repeats = 0, frames = 0;
  for (const std::string& name : BuiltinSceneNames()) {
    Scene scene = LoadScene(name, {});
    StageCache cache(scene);
    Composer composer(cache, 320, 180);
    const int n = FrameCount(composer.duration(), 15);
    std::vector<PanelTime> previous = composer.times(0);
    std::vector<DrawItem> previous_items = composer.frame(0).items;
    for (int f = 1; f < n; ++f, ++frames) {
      const std::vector<PanelTime> times = composer.times(f / 15.0);
      const std::vector<DrawItem> items = composer.frame(f / 15.0).items;
      CHECK(composer.draw(times).items == items);
      if (times == previous) {
        INFO(name << " frame " << f);
        CHECK(items == previous_items);
        ++repeats;
      }
      previous = times;
      previous_items = items;
    }
  }
  CHECK(repeats > 0);
  CHECK(repeats < frames);

  // A planar hold repeats; a 3D hold does not (the camera orbits), nor does a keyframed stage's
  Scene scene = ParseScene(R"(
view = { orbit = 10 }
[[stage]]
warp = "square"
hold = 1
[[stage]]
warp = "uniform_hemisphere"
transition = 1
hold = 1
[[stage]]
warp = "exponential"
transition = 1
hold = 2
rate = { keys = [[0, 1], [1.5, 3]] }
)",
                           "t.toml", "t");
  StageCache cache(scene);
  Composer composer(cache, 320, 180);
  CHECK(composer.times(0.2) == composer.times(0.6));  // the square's hold
  CHECK(composer.times(2.2) != composer.times(2.6));  // the hemisphere's hold, orbiting
  CHECK(composer.times(4.2) != composer.times(4.4));  // the rate still changing
  CHECK(composer.times(5.6) == composer.times(5.9));  // past the last key: the rate holds
}

TEST_CASE("every text of every built-in scene is at least 11 px at draft size", "[anim][render]") {
  // Every frame of a draft (854x480, 15 fps) and every stage's still
  for (const std::string& name : BuiltinSceneNames()) {
    Scene scene = LoadScene(name, {});
    StageCache cache(scene);
    Composer composer(cache, 854, 480);
    float smallest = 1e9f;
    std::string text;
    auto check = [&](const DrawList& list) {
      for (const DrawItem& item : list.items)
        if (const auto* t = std::get_if<Text>(&item); t && t->size < smallest)
          smallest = t->size, text = t->utf8;
    };
    const int n = FrameCount(composer.duration(), 15);
    for (int f = 0; f < n; ++f) check(composer.frame(f / 15.0));
    for (std::size_t p = 0; p < scene.panels.size(); ++p)
      for (std::size_t k = 0; k < scene.panels[p].stages.size(); ++k)
        check(composer.still(static_cast<int>(p), static_cast<int>(k)));
    INFO(name << ": \"" << text << "\" at " << smallest << " px");
    CHECK(smallest >= 11.0f);
  }
}
