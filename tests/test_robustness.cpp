// Hostile input, interruption, full disks and extreme sizes: each ends in a one-line message and
// exit 1 (2 for bad usage), never a signal or a hang, and never a file under the real name.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <future>
#include <mutex>
#include <set>
#include <memory>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include "app/memory.h"
#include "app/pipeline.h"
#include "cli.h"
#include "math/per_thread.h"
#include "pixels/pages.h"

using namespace warpreel::test;
namespace fs = std::filesystem;

namespace {

const std::string kStage = "[[stage]]\nwarp = \"square\"\nhold = 0.2\n";
const std::string kFlags = " -o out.mp4 --quality draft --size 64x64 --quiet";

/// A scene file, flags for `warpreel`, and what must come back (status 0: it must work).
struct Hostile {
  std::string what;
  std::string scene;  ///< written to scene.toml when not empty
  std::string args;
  std::string fragment;  ///< part of the message
  int status;
};

std::string Stage(const std::string& warp, const std::string& extra) {
  return "[[stage]]\nwarp = \"" + warp + "\"\nhold = 0.2\n" + extra;
}

std::string Render(const std::string& flags = "") {
  return "render scene.toml" + kFlags + " " + flags;
}

std::vector<Hostile> HostileScenes() {
  return {
      {"unknown key", kStage + "colour = 1\n", Render(),
       "scene.toml:4:1: unknown key \"colour\" in a square stage", 1},
      {"unknown top key", "titel = \"x\"\n" + kStage, Render(),
       "scene.toml:1:1: unknown key \"titel\" in the scene; did you mean \"title\"?", 1},
      {"wrong type", "[[stage]]\nwarp = 3\n", Render(),
       "scene.toml:2:8: warp must be a string, not an integer", 1},
      {"missing warp", "[[stage]]\nhold = 1\n", Render(), "scene.toml:1:1: this stage has no warp",
       1},
      {"count 0", "[points]\ncount = 0\n" + kStage, Render(),
       "scene.toml:2:9: count must be at least 1, not 0", 1},
      {"count -5", "[points]\ncount = -5\n" + kStage, Render(),
       "scene.toml:2:9: count must be at least 1", 1},
      {"count 1e12", "[points]\ncount = 1e12\n" + kStage, Render(),
       "scene.toml:2:9: count = 1000000000000 is more than 4000000 points", 1},
      {"count 2.5", "[points]\ncount = 2.5\n" + kStage, Render(),
       "scene.toml:2:9: count must be an integer, not a number", 1},
      {"count beyond 64 bits", "[points]\ncount = 99999999999999999999\n" + kStage, Render(),
       "scene.toml:2:", 1},
      {"seed negative", "[points]\nseed = -1\n" + kStage, Render(),
       "scene.toml:2:8: seed must be >= 0", 1},
      {"unknown pattern", "[points]\npattern = \"sobel\"\n" + kStage, Render(),
       "did you mean \"sobol\"?", 1},
      {"explicit u at 1", "[points]\npattern = \"explicit\"\nu = [[1.0, 0.5]]\n" + kStage, Render(),
       "scene.toml:3:7: uniforms lie in [0, 1), not 1", 1},
      {"explicit without u", "[points]\npattern = \"explicit\"\n" + kStage, Render(),
       "needs u = [[u1, u2], ...]", 1},
      {"alpha 0", Stage("ggx_ndf", "alpha_x = 0\n"), Render(),
       "scene.toml:4:11: ggx_ndf: alpha_x = 0 is outside", 1},
      {"alpha negative", Stage("ggx_vndf", "alpha_y = -0.1\n"), Render(),
       "scene.toml:4:11: ggx_vndf: alpha_y = -0.1 is outside", 1},
      {"alpha nan", Stage("ggx_ndf", "alpha_x = nan\n"), Render(),
       "scene.toml:4:11: alpha_x must be a finite number, not nan", 1},
      {"alpha inf", Stage("ggx_ndf", "alpha_y = -inf\n"), Render(),
       "scene.toml:4:11: alpha_y must be a finite number", 1},
      {"g = 1", Stage("henyey_greenstein", "g = 1\n"), Render(),
       "scene.toml:4:5: henyey_greenstein: g = 1 is outside (-1, 1)", 1},
      {"g = -1", Stage("henyey_greenstein", "g = -1.0\n"), Render(),
       "scene.toml:4:5: henyey_greenstein: g = -1 is outside (-1, 1)", 1},
      {"kappa < 0", Stage("von_mises_fisher", "kappa = -2\n"), Render(),
       "scene.toml:4:9: von_mises_fisher: kappa = -2 is outside", 1},
      {"rate 0", Stage("exponential", "rate = 0\n"), Render(),
       "scene.toml:4:8: exponential: rate = 0 is outside", 1},
      {"collinear triangle", Stage("triangle_fold", "p = [0, 0]\nq = [1, 1]\nr = [2, 2]\n"),
       Render(), "is degenerate", 1},
      {"repeated vertices",
       Stage("triangle_low_distortion", "p = [1, 1]\nq = [1, 1]\nr = [1, 1]\n"), Render(),
       "is degenerate", 1},
      {"vertex of 4 numbers", Stage("triangle_fold", "p = [0, 0, 0, 0]\n"), Render(),
       "scene.toml:4:5: p must be [x, y] or [x, y, z]", 1},
      {"vertex nan", Stage("triangle_fold", "q = [nan, 0]\n"), Render(),
       "scene.toml:4:6: q must be a finite number, not nan", 1},
      {"negative hold", "[[stage]]\nwarp = \"square\"\nhold = -1\n", Render(),
       "scene.toml:3:8: hold must be >= 0 seconds, not -1", 1},
      {"negative transition", kStage + Stage("uniform_disk_polar", "transition = -0.5\n"), Render(),
       "scene.toml:7:14: transition must be >= 0 seconds", 1},
      {"hold of a year", "[[stage]]\nwarp = \"square\"\nhold = 3e7\n", Render(),
       "scene.toml:3:8: hold = 30000000 s is longer than an hour", 1},
      {"all durations zero",
       "[[stage]]\nwarp = \"square\"\nhold = 0\n[[stage]]\nwarp = \"uniform_disk_polar\"\nhold = "
       "0\ntransition = 0\n",
       Render(), "every hold and transition is 0, so only the last of the 2 stages would be seen",
       1},
      {"keyframe outside its stage",
       kStage + Stage("ggx_ndf", "transition = 1\nalpha_x = { keys = [[0, 0.1], [5, 0.5]] }\n"),
       Render(), "a keyframe of alpha_x at t = 5 s lies outside its stage, which lasts 1.2 s", 1},
      {"keyframe times decreasing",
       kStage + Stage("ggx_ndf", "alpha_x = { keys = [[1, 0.1], [0.5, 0.5]] }\n"), Render(),
       "keyframe times must increase (0.5 after 1)", 1},
      {"keyframe at negative time", kStage + Stage("ggx_ndf", "alpha_x = { keys = [[-1, 0.1]] }\n"),
       Render(), "keyframe time must be >= 0 seconds", 1},
      {"keyframe value out of range",
       kStage + Stage("ggx_ndf", "alpha_x = { keys = [[0, 0.1], [0.5, -0.1]] }\n"), Render(),
       "scene.toml:7:37: ggx_ndf: alpha_x = -0.1 is outside", 1},
      {"keyframes empty", kStage + Stage("ggx_ndf", "alpha_x = { keys = [] }\n"), Render(),
       "need at least one [t, value]", 1},
      {"keyframe of a vector", kStage + Stage("triangle_fold", "p = { keys = [[0, 1]] }\n"),
       Render(), "p must be an array, not a table", 1},
      {"unknown easing",
       kStage + Stage("ggx_ndf", "alpha_x = { keys = [[0, 0.1]], ease = \"bounce\" }\n"), Render(),
       "unknown easing \"bounce\"", 1},
      {"malformed TOML", "[[stage]\nwarp = \"square\"\n", Render(), "scene.toml:1:", 1},
      {"unterminated string", "title = \"never closed\n" + kStage, Render(), "scene.toml:1:", 1},
      {"duplicate key", "[[stage]]\nwarp = \"square\"\nwarp = \"cube\"\n", Render(),
       "scene.toml:3:", 1},
      // toml++ 3.3 reaches __builtin_unreachable on these (its issues #190, #295)
      {"bare non-ASCII", kStage + "label = θ\n", Render(),
       "scene.toml:4:9: U+03B8 outside a quoted string", 1},
      {"non-ASCII in a number", kStage + "hold = 1.5§\n", Render(),
       "scene.toml:4:11: U+00A7 in a value", 1},
      {"non-ASCII after a line-ending backslash", kStage + "label = \"\"\"\\\n§\"\"\"\n", Render(),
       "scene.toml:5:1: U+00A7 after a backslash", 1},
      {"non-ASCII in strings and comments is fine",
       "title = \"θ → φ\"  # π\n" + kStage + "label = '''Φ⁻¹'''\n", Render(), "wrote out.mp4", 0},
      {"empty file", "\n", Render(), "the scene has no [[stage]]", 1},
      {"comments only", "# nothing here\n", Render(), "the scene has no [[stage]]", 1},
      {"empty stage list", "stage = []\n", Render(), "scene.toml:1:9: the stage list is empty", 1},
      {"[stage] with one bracket", "[stage]\nwarp = \"square\"\n", Render(),
       "scene.toml:1:1: write [[stage]] (or [[panel.stage]]) with two brackets", 1},
      {"stage list of numbers", "stage = [1, 2]\n", Render(),
       "scene.toml:1:10: a stage must be a table, not an integer", 1},
      {"stage and panel", kStage + "[[panel]]\n", Render(),
       "either [[stage]] or [[panel]], not both", 1},
      {"empty panel list", "panel = []\n", Render(), "the panel list is empty", 1},
      {"deep nesting", "a = " + std::string(5000, '[') + std::string(5000, ']') + "\n", Render(),
       "scene.toml:1:", 1},
      {"view out of range", kStage + "[view]\nscale = 0\n", Render(),
       "scene.toml:5:9: scale must lie in [0.05, 20], not 0", 1},
      {"highlight id out of range", "[points]\ncount = 16\n" + kStage + "[highlight]\nids = [16]\n",
       Render(), "ids must lie in [0, 16), not 16", 1},
      {"a label of 20 MB", kStage + "label = \"" + std::string(20u << 20, 'x') + "\"\n", Render(),
       "scene.toml:4:9: a string of 20971520 bytes; a title, label or caption may have at most "
       "4096 (4 KiB)",
       1},
      {"a title of 20 MB", "title = '" + std::string(20u << 20, 'x') + "'\n" + kStage, Render(),
       "scene.toml:1:9: a string of 20971520 bytes", 1},
      {"a label of 5 kB", kStage + "label = \"" + std::string(5000, 'x') + "\"\n", Render(),
       "scene.toml:4:9: label is 5000 bytes long; a label may have at most 4096 (4 KiB)", 1},
      {"a thousand and one stages",
       "stage = [" +
           [] {
             std::string s;
             for (int i = 0; i < 1001; ++i) s += "{warp = \"square\"},";
             return s;
           }() +
           "]\n",
       Render(), "1001 stages are more than the 1000", 1},
      // A scene's own warps (tests/test_formula.cpp has every message of the formula compiler)
      {"an unknown name in a formula",
       "[[warp]]\nname = \"w\"\ndomain = \"disk\"\nsample = [\"sqrt(u1)*cos(2*pi*u3)\", \"rr\"]\n"
       "[[stage]]\nwarp = \"w\"\n",
       Render(), "scene.toml:4:37: sample y of warp \"w\": unknown name \"rr\"", 1},
      {"a root of a negative at some u",
       "[[warp]]\nname = \"w\"\ndomain = \"plane\"\nsample = [\"sqrt(u1 - 0.5)\", \"u2\"]\n"
       "[[stage]]\nwarp = \"w\"\n",
       Render(), "sample x = sqrt(u1 - 0.5) (scene.toml:4:12) is NaN at u = (0, 0)", 1},
      {"a formula of 5 kB",
       "[[warp]]\nname = \"w\"\ndomain = \"plane\"\nsample = [\"u1" + std::string(5000, ' ') +
           "\", \"u2\"]\n[[stage]]\nwarp = \"w\"\n",
       Render(), "the formula is 5002 bytes long; at most 4096", 1},
      {"65 lets",
       "[[warp]]\nname = \"w\"\ndomain = \"plane\"\nlet = [" +
           [] {
             std::string s;
             for (int i = 0; i < 65; ++i) s += "\"a" + std::to_string(i) + " = u1\",";
             return s;
           }() +
           "]\nsample = [\"u1\", \"u2\"]\n[[stage]]\nwarp = \"w\"\n",
       Render(), "warp \"w\" has 65 let bindings; at most 64", 1},
      {"a keyframed parameter outside its range",
       "[[warp]]\nname = \"w\"\ndomain = \"disk\"\nparams = { k = { value = 0.5, min = 0, max = 1 "
       "} }\n"
       "sample = [\"k*sqrt(u1)*cos(2*pi*u2)\", \"k*sqrt(u1)*sin(2*pi*u2)\"]\n[[stage]]\nwarp = "
       "\"w\"\n"
       "k = { keys = [[0, 0.5], [0.1, 2]] }\n",
       Render(), "k = 2 is outside [0, 1]", 1},
      // TeX math in labels (tests/test_tex.cpp has the loop and the writes outside TeX's folder)
      {"a TeX error", kStage + "label = '$\\cos\\thetaa$'\n", Render(),
       "scene.toml:4:9: in label: Undefined control sequence at \"\\thetaa\" in $\\cos\\thetaa$",
       1},
      {"a formula reading /etc/passwd", kStage + "label = '$\\input{/etc/passwd}$'\n", Render(),
       "scene.toml:4:9: in label: LaTeX Error: File `/etc/passwd.tex' not found", 1},
      {"a formula never closed", kStage + "label = 'costs $5'\n", Render(),
       "scene.toml:4:9: in label: the $ at character 7 opens a formula that is never closed", 1},
      // The label's own 4 KiB limit comes first: no formula longer than 4 KiB reaches TeX
      {"a formula of 4097 bytes", kStage + "label = '$" + std::string(4097, 'x') + "$'\n", Render(),
       "scene.toml:4:9: label is 4099 bytes long; a label may have at most 4096 (4 KiB)", 1},
      {"a formula asking for the shell", kStage + "label = '$x\\immediate\\write18{echo}$'\n",
       Render(), "", 0},
  };
}

std::vector<Hostile> HostileFlags() {
  return {
      {"--fps 0", kStage, Render("--fps 0"), "--fps", 2},
      {"--fps -3", kStage, Render("--fps -3"), "--fps", 2},
      {"--size 0x0", kStage, "render scene.toml -o out.mp4 --size 0x0",
       "width and height must lie in [16, 8192]", 2},
      {"--size 100000x100000", kStage, "render scene.toml -o out.mp4 --size 100000x100000",
       "must lie in [16, 8192]", 2},
      {"--size beyond int", kStage, "render scene.toml -o out.mp4 --size 99999999999x16",
       "expected WIDTHxHEIGHT", 2},
      {"--size 64", kStage, "render scene.toml -o out.mp4 --size 64", "expected WIDTHxHEIGHT", 2},
      {"odd size for mp4", kStage, "render scene.toml -o out.mp4 --size 65x64",
       "mp4 needs an even width and height", 1},
      {"odd size for webm", kStage, "render scene.toml -o out.webm --size 64x17",
       "webm needs an even width and height", 1},
      {"--frames 5:2", kStage, Render("--frames 5:2"), "A must be less than B", 2},
      {"--frames a:b", kStage, Render("--frames a:b"), "A and B must be frame numbers", 2},
      {"--frames 5", kStage, Render("--frames 5"), "expected A:B", 2},
      {"--frames -1:3", kStage, Render("--frames -1:3"), "A and B must be frame numbers", 2},
      {"--frames past the end", kStage, Render("--frames 0:1000"),
       "--frames 0:1000: the scene has frames 0:3 at 15 fps", 1},
      {"--count 0", kStage, Render("--count 0"), "--count", 2},
      {"--count 2.5", kStage, Render("--count 2.5"), "--count", 2},
      {"--count 1e9", kStage, Render("--count 1000000000"),
       "is more than 4000000 points (about 24000 MB per stage); pass --allow-huge", 1},
      {"--threads 0", kStage, Render("--threads 0"), "--threads", 2},
      {"--lookahead for a GIF", kStage, "render scene.toml -o out.gif --lookahead 5",
       "--lookahead: x264's, for .mp4 only", 1},
      {"--lookahead 251", kStage, Render("--lookahead 251"), "--lookahead", 2},
      {"--yuv444 for an MP4", kStage, Render("--yuv444"), "--yuv444: for .webm only", 1},
      {"--quality superb", kStage, Render("--quality superb"), "--quality", 2},
      {"--set a label of 100 kB", kStage,
       Render("--set stage.1.label=" + std::string(100'000, 'x')),
       "(100014 bytes): a string of 100000 bytes; a title, label or caption may have at most 4096",
       1},
      {"--set a label of 5 kB", kStage, Render("--set stage.1.label=" + std::string(5000, 'x')),
       "(5014 bytes): label is 5000 bytes long; a label may have at most 4096 (4 KiB)", 1},
      {"--set stage 0", kStage, Render("--set stage.0.hold=1"),
       "--set stage.0.hold=1: there is no stage.0 (the scene has 1 of them, counted from 1)", 1},
      {"--set stage 2 of 1", kStage, Render("--set stage.2.hold=1"), "there is no stage.2", 1},
      {"--set unknown path", kStage, Render("--set foo.bar=1"),
       "--set foo.bar=1: unknown key \"foo\" in the scene", 1},
      {"--set misspelled key", kStage, Render("--set stage.1.hodl=1"),
       "--set stage.1.hodl=1: unknown key \"hodl\" in a square stage; did you mean \"hold\"?", 1},
      {"--set into a value", kStage, Render("--set stage.1.hold.x=1"),
       "stage.1.hold is not a table", 1},
      {"--set without =", kStage, Render("--set nonsense"), "expected KEY=VALUE", 1},
      {"--set empty key", kStage, Render("--set =3"), "expected KEY=VALUE", 1},
      {"--set trailing dot", kStage, Render("--set stage.1.=3"), "is not a dotted path", 1},
      {"--set bad value", kStage, Render("--set stage.1.hold=-2"),
       "--set stage.1.hold=-2: hold must be >= 0 seconds", 1},
      {"--set nan", kStage, Render("--set stage.1.warp=ggx_ndf --set stage.1.alpha_x=nan"),
       "--set stage.1.alpha_x=nan: alpha_x must be a finite number", 1},
      {"--set out of range", kStage, Render("--set stage.1.warp=ggx_ndf --set stage.1.alpha_x=0"),
       "--set stage.1.alpha_x=0: ggx_ndf: alpha_x = 0 is outside", 1},
      {"--set smuggles a table", kStage, Render("--set 'stage.1.hold=1\n[points]\ncount=0'"),
       "--set stage.1.hold=1\\n[points]\\ncount=0: hold must be a number", 1},
      {"--set unbalanced quote", kStage, Render("--set \"stage.1.hold='\""),
       "--set stage.1.hold=': hold must be a number, not a string", 1},
      {"--set whole stage", kStage, Render("--set 'stage.1={warp=\"ggx_ndf\", alpha_x=-1}'"),
       "ggx_ndf: alpha_x = -1 is outside", 1},
      {"unknown extension", kStage, "render scene.toml -o out.avi --size 64x64",
       "-o out.avi: unknown video format", 1},
      {"no extension", kStage, "render scene.toml -o out --size 64x64",
       "-o out: unknown video format", 1},
      {"output into a missing folder", kStage, "render scene.toml -o missing/out.mp4 --size 64x64",
       "missing/out.mp4: the folder missing does not exist", 1},
      {"output is a folder", kStage, "render scene.toml -o folder.mp4 --size 64x64",
       "folder.mp4: is a folder", 1},
      {"no such scene file", "", "render nowhere.toml -o out.mp4",
       "nowhere.toml: no such scene file", 1},
      {"no such built-in", "", "render cosine_hemisphre -o out.mp4",
       "did you mean \"cosine_hemisphere\"?", 1},
      {"a folder as scene", "", "render folder.mp4/ -o out.mp4", "is a folder, not a scene file",
       1},
      {"100000 frames at 4k", kStage,
       "render scene.toml -o out.mp4 --quality 4k --set stage.1.hold=1700",
       "102000 frames of 3840x2160 with 1024 points are about", 1},
      {"points times stages",
       "[points]\ncount = 4000000\n" +
           [] {
             std::string s;
             for (int i = 0; i < 50; ++i) s += kStage;
             return s;
           }(),
       Render(), "4000000 points through 50 stages at 64x64 need about", 1},
      {"8192x8192 video", kStage, "render scene.toml -o out.mp4 --size 8192x8192",
       "1024 points through 1 stage at 8192x8192 need about 15.", 1},
      {"stage 0", kStage, "stage scene.toml --stage 0 -o still.png",
       "--stage 0: the scene has stages 1 to 1", 1},
      {"stage by unknown name", kStage, "stage scene.toml --stage cube -o still.png",
       "--stage cube: no stage of this scene uses that warp", 1},
      {"still with a video extension", kStage, "stage scene.toml --stage 1 -o still.mp4",
       "a still is .png or .svg", 1},
      {"--png-frames into a file", kStage, Render("--png-frames scene.toml"),
       "--png-frames scene.toml: cannot create the folder", 1},
      {"points into a missing folder", kStage,
       "stage scene.toml --stage 1 -o still.png --points missing/p.csv",
       "missing/p.csv: the folder missing does not exist", 1},
  };
}

/// Everything in dir but what the case put there itself.
std::vector<std::string> Leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string name = e.path().filename().string();
    if (name != "scene.toml" && name != "folder.mp4" && name != "out.mp4") names.push_back(name);
  }
  return names;
}

// Runs the cases a few at a time (most of a failing run is loading libav), checking in order.
void RunHostile(const std::vector<Hostile>& cases) {
  constexpr std::size_t kAtOnce = 6;
  for (std::size_t batch = 0; batch < cases.size(); batch += kAtOnce) {
    std::vector<std::unique_ptr<TempDir>> dirs;
    std::vector<std::future<CommandResult>> results;
    for (std::size_t i = batch; i < std::min(cases.size(), batch + kAtOnce); ++i) {
      const Hostile& c = cases[i];
      dirs.push_back(std::make_unique<TempDir>("hostile" + std::to_string(i)));
      const fs::path& dir = dirs.back()->path;
      if (!c.scene.empty()) WriteFile(dir / "scene.toml", c.scene);
      fs::create_directory(dir / "folder.mp4");
      results.push_back(
          std::async(std::launch::async, [&c, dir] { return RunWarpreel(c.args, dir); }));
    }
    for (std::size_t j = 0; j < results.size(); ++j) {
      const Hostile& c = cases[batch + j];
      CommandResult r = results[j].get();
      INFO(c.what << ": warpreel " << c.args << "\n" << r.output);
      CHECK(r.status == c.status);
      CHECK_THAT(r.output, Catch::Contains(c.fragment));
      if (c.status == 1) {
        CHECK_THAT(r.output, Catch::StartsWith("error: "));
        CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
      }
      CHECK(Leftovers(dirs[j]->path).empty());
      CHECK(fs::exists(dirs[j]->path / "out.mp4") == (c.status == 0));
    }
  }
}

/// Starts warpreel with args (not through a shell), its stderr into log and its stdout into
/// the file descriptor out (or /dev/null).
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log, int out = -1) {
  std::vector<std::string> argv_storage = {WARPREEL_BINARY};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (out >= 0)
    posix_spawn_file_actions_adddup2(&actions, out, 1);
  else
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, WARPREEL_BINARY, &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// The exit status of pid (128 + signal when killed), or -1 after timeout seconds (then it is
/// killed).
int WaitFor(pid_t pid, double timeout) {
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The largest temporary of the render in dir, 0 when there is none.
std::uintmax_t TemporarySize(const fs::path& dir) {
  std::uintmax_t size = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos)
      size = std::max(size, e.file_size());
  return size;
}

/// A render interrupted once the encoder has written real frames: exit 1, the old file intact.
void Interrupt(const std::vector<int>& signals) {
  // A second signal may end the process before it prints anything
  bool message_expected = signals.size() == 1;
  TempDir dir("interrupt");
  fs::path out = dir.path / "out.mp4", log = dir.path / "log.txt";
  WriteFile(out, "precious");
  // Several seconds of preview: the last stage held for 20 s
  pid_t pid = Spawn({"render", "cosine_hemisphere", "--quality", "preview", "--set",
                     "stage.3.hold=20", "--quiet", "--threads", "2", "-o", out.string()},
                    log);
  REQUIRE(pid > 0);
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TemporarySize(dir.path) < 4096 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CHECK(TemporarySize(dir.path) >= 4096);  // the render is under way
  for (int s : signals) {
    ::kill(pid, s);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = WaitFor(pid, 60);
  std::string message = ReadFile(log);
  INFO(message);
  CHECK(status == 1);
  if (message_expected) CHECK(message == "error: interrupted; no output was written\n");
  CHECK(ReadFile(out) == "precious");
  for (const auto& e : fs::directory_iterator(dir.path)) {
    INFO(e.path());
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  }
}

/// A tmpfs of size at dir for as long as it lives, where mounting is allowed (root, not in CI).
struct SmallDisk {
  fs::path dir;
  bool mounted = false;
  SmallDisk(const fs::path& at, const std::string& size) : dir(at) {
    fs::create_directories(dir);
    std::string command =
        "mount -t tmpfs -o size=" + size + " tmpfs '" + dir.string() + "' 2>/dev/null";
    mounted = ::geteuid() == 0 && std::system(command.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted) std::system(("umount '" + dir.string() + "'").c_str());
  }
};

}  // namespace

TEST_CASE("hostile scene files get file:line:col, exit 1 and no output", "[robust]") {
  RunHostile(HostileScenes());
}

TEST_CASE("hostile flags get a message, exit 1 or 2 for bad usage, and no output", "[robust]") {
  RunHostile(HostileFlags());
}

TEST_CASE("files that are not TOML scenes are refused", "[robust]") {
  TempDir dir("notscene");
  WriteFile(dir.path / "binary.toml", std::string("\x7f"
                                                  "ELF\x02\x01\x01\0\0\0",
                                                  10));
  WriteFile(dir.path / "latin1.toml", "title = \"caf\xe9\"\n" + kStage);
  WriteFile(dir.path / "bom.toml", "\xef\xbb\xbf" + kStage);  // a UTF-8 byte order mark is fine
  {
    std::ofstream huge(dir.path / "huge.toml", std::ios::binary);
    std::string line = "# " + std::string(1021, 'x') + "\n";
    for (int i = 0; i < 65 * 1024; ++i) huge << line;
  }
  struct {
    const char* file;
    const char* fragment;
  } cases[] = {{"binary.toml", "binary.toml: is a binary file, not a TOML scene"},
               {"latin1.toml", "latin1.toml:1:"},
               {"huge.toml", "huge.toml: larger than 64 MB"}};
  for (auto& c : cases) {
    CommandResult r = RunWarpreel(std::string("render ") + c.file + kFlags, dir.path);
    INFO(c.file << ": " << r.output);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::StartsWith("error: ") && Catch::Contains(c.fragment));
    CHECK_FALSE(fs::exists(dir.path / "out.mp4"));
  }
  CommandResult bom = RunWarpreel("render bom.toml" + kFlags, dir.path);
  INFO(bom.output);
  CHECK(bom.status == 0);
}

TEST_CASE("an unwritable folder is refused before rendering", "[robust]") {
  TempDir dir("unwritable");
  WriteFile(dir.path / "scene.toml", kStage);
  fs::path locked = dir.path / "locked";
  fs::create_directory(locked);
  // root ignores permission bits; the immutable attribute stops root too, where chattr works
  bool is_locked =
      ::geteuid() == 0
          ? std::system(("chattr +i '" + locked.string() + "' 2>/dev/null").c_str()) == 0
          : (fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec), true);
  if (!is_locked) {
    WARN("cannot make a folder unwritable here; skipped");
    return;
  }
  for (const char* out : {"locked/out.mp4", "locked/out.gif", "locked/out.y4m"}) {
    CommandResult r =
        RunWarpreel("render scene.toml --size 64x64 --quiet -o " + std::string(out), dir.path);
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::StartsWith(std::string("error: ") + out +
                                           ": cannot write into the folder locked"));
  }
  CommandResult frames =
      RunWarpreel("render scene.toml --size 64x64 --quiet --png-frames locked", dir.path);
  CHECK(frames.status == 1);
  CHECK_THAT(frames.output, Catch::Contains("cannot write into the folder locked"));
  CommandResult still = RunWarpreel("stage scene.toml --stage 1 -o locked/still.png", dir.path);
  CHECK(still.status == 1);
  CHECK_THAT(still.output, Catch::Contains("cannot write into the folder locked"));
  if (::geteuid() == 0)
    std::system(("chattr -i '" + locked.string() + "'").c_str());
  else
    fs::permissions(locked, fs::perms::owner_all);
  CHECK(fs::is_empty(locked));
}

TEST_CASE("a full disk is an error naming the output, with nothing left behind", "[robust]") {
  TempDir dir("fulldisk");
  SmallDisk disk(dir.path / "disk", "160k");
  if (!disk.mounted) {
    WARN("cannot mount a small tmpfs here (needs root); skipped");
    return;
  }
  for (const char* out : {"out.y4m", "out.mp4", "out.gif", "out.webm"}) {
    // Lossless H.264 and VP9, and a dithered GIF, outgrow 160 kB within a few seconds of frames
    CommandResult r = RunWarpreel(
        "render cosine_hemisphere --size 320x180 --fps 10 --crf 0 --preset ultrafast --quiet -o "
        "disk/" +
            std::string(out),
        dir.path);
    INFO(r.output);
    CHECK(r.status == 1);
    CHECK_THAT(r.output, Catch::StartsWith(std::string("error: disk/") + out + ": ") &&
                             Catch::Contains("No space left on device"));
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK(fs::is_empty(disk.dir));
  }
  // A disk that is full already is refused before rendering
  WriteFile(disk.dir / "filler", std::string(150 << 10, 'x'));
  CommandResult full =
      RunWarpreel("render cosine_hemisphere --quality draft --quiet -o disk/out.mp4", dir.path);
  CHECK(full.status == 1);
  CHECK_THAT(full.output, Catch::Contains("disk/out.mp4: the disk of disk is full"));
}

TEST_CASE("SIGINT or SIGTERM halfway leaves the old file and no temporary", "[robust]") {
  SECTION("SIGINT") {
    Interrupt({SIGINT});
  }
  SECTION("SIGTERM") {
    Interrupt({SIGTERM});
  }
  SECTION("Ctrl-C twice ends at once, still without a temporary") {
    Interrupt({SIGINT, SIGINT});
  }
}

TEST_CASE("the temporary of a run killed outright is removed by the next run", "[robust]") {
  TempDir dir("killed");
  fs::path out = dir.path / "out.mp4";
  pid_t pid = Spawn({"render", "cosine_hemisphere", "--quality", "preview", "--set",
                     "stage.3.hold=20", "--quiet", "-o", out.string()},
                    dir.path / "log.txt");
  REQUIRE(pid > 0);
  auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (TemporarySize(dir.path) < 4096 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGKILL);  // as the OOM killer would: no handler runs
  CHECK(WaitFor(pid, 30) == 128 + SIGKILL);
  CHECK(TemporarySize(dir.path) >= 4096);
  CommandResult again =
      RunWarpreel("render cosine_hemisphere --size 64x64 --fps 5 --quiet -o out.mp4", dir.path);
  INFO(again.output);
  CHECK(again.status == 0);
  for (const auto& e : fs::directory_iterator(dir.path)) {
    INFO(e.path());
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  }
}

TEST_CASE("warpreel and what it starts run without transparent huge pages", "[robust]") {
  // The kernel says so in /proc/PID/status since Linux 5.0; an older one cannot be checked
  if (warpreel::HugePagesEnabled() < 0) {
    WARN("this kernel's /proc/self/status has no THP_enabled line");
    return;
  }
  SECTION("a render, seen from outside while it runs") {
    TempDir dir("thp");
    pid_t pid = Spawn({"render", "cosine_hemisphere", "--quality", "preview", "--set",
                       "stage.3.hold=20", "--quiet", "-o", (dir.path / "out.mp4").string()},
                      dir.path / "log.txt");
    REQUIRE(pid > 0);
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (TemporarySize(dir.path) < 4096 && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    const std::string status = ReadFile("/proc/" + std::to_string(pid) + "/status");
    ::kill(pid, SIGTERM);
    CHECK(WaitFor(pid, 60) == 1);  // interrupted: its message, no output
    CHECK_THAT(status, Catch::Contains("THP_enabled:\t0"));
  }
  SECTION("the function main calls, and a process this one starts") {
    CHECK(warpreel::TurnOffHugePages());
    CHECK(warpreel::HugePagesEnabled() == 0);
    CommandResult child = RunShell("grep THP_enabled /proc/self/status");
    CHECK_THAT(child.output, Catch::Contains("THP_enabled:\t0"));
  }
}

namespace {

/// Page faults the calling thread has taken so far.
long ThreadFaults() {
  rusage usage{};
  getrusage(RUSAGE_THREAD, &usage);
  return usage.ru_minflt;
}

/// Writes every page of a new block of bytes, frees it, and returns the faults that took.
long FaultsOfFreshBlock(std::size_t bytes) {
  const long before = ThreadFaults();
  auto* p = static_cast<char*>(std::malloc(bytes));
  REQUIRE(p);
  std::memset(p, 1, bytes);
  asm volatile("" : : "r"(p) : "memory");  // the writes happen
  std::free(p);
  return ThreadFaults() - before;
}

}  // namespace

TEST_CASE("a frame's blocks freed and taken again are not fresh pages again", "[robust]") {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  WARN("the sanitizers' allocators keep freed blocks apart (quarantine): not measurable here");
#else
  REQUIRE(warpreel::KeepFreedMemory());
  constexpr std::size_t kBytes = std::size_t(8) << 20;  // a 1080p surface: 2048 pages
  FaultsOfFreshBlock(kBytes);
  // glibc's default hands a block this size back to the kernel when it is freed, and the next
  // one faults in all 2048 pages again
  CHECK(FaultsOfFreshBlock(kBytes) < 64);
  CHECK(FaultsOfFreshBlock(kBytes / 2) < 64);
#endif
}

TEST_CASE("the heap kept ahead of the encoder's frames hands out pages already faulted in",
          "[robust]") {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  WARN("the sanitizers' allocators keep freed blocks apart (quarantine): not measurable here");
#else
  REQUIRE(warpreel::KeepFreedMemory());
  constexpr std::size_t kFrame = std::size_t(6) << 20, kFrames = 8;  // x264's, ~7 MB at 1080p
  const auto take_frames = [&](bool ahead) {
    warpreel::PagesAhead pages(2 * kFrame);
    std::vector<char*> frames;
    long faults = 0;
    for (std::size_t i = 0; i < kFrames; ++i) {
      if (ahead) pages.keep();
      const long before = ThreadFaults();
      auto* p = static_cast<char*>(std::malloc(kFrame));
      REQUIRE(p);
      std::memset(p, 1, kFrame);
      asm volatile("" : : "r"(p) : "memory");
      faults += ThreadFaults() - before;
      frames.push_back(p);
    }
    for (char* p : frames) std::free(p);
    return faults;
  };
  // Each time fresh heap: the frames kept are not freed until all are taken, and the heap
  // grows past them (the second run takes the first one's pages: measured first)
  const long ahead = take_frames(true);
  CHECK(ahead < 64);
  std::vector<char*> held;  // keeps the heap's faulted-in pages out of the next run's way
  for (std::size_t i = 0; i < kFrames + 2; ++i)
    held.push_back(static_cast<char*>(std::malloc(kFrame)));
  const long without = take_frames(false);
  for (char* p : held) std::free(p);
  CHECK(without > long(kFrames * kFrame / 4096 / 2));  // ~1536 faults a frame
#endif
}

TEST_CASE("pages populated ahead of their first writes do not fault on them", "[robust]") {
  constexpr std::size_t kBytes = std::size_t(8) << 20;
  void* mapped = mmap(nullptr, kBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  REQUIRE(mapped != MAP_FAILED);
  auto* bytes = static_cast<char*>(mapped);
  // Not from the first byte: the pages wholly inside the range only
  if (!warpreel::PopulatePages(bytes + 100, kBytes - 100)) {
    munmap(mapped, kBytes);
    WARN("this kernel has no MADV_POPULATE_WRITE (Linux 5.14)");
    return;
  }
  const long before = ThreadFaults();
  std::memset(bytes + 4096, 7, kBytes - 4096);
  const long after = ThreadFaults();
  bytes[0] = 1;  // the partial first page was left to its first write
  const long first_page = ThreadFaults() - after;
  munmap(mapped, kBytes);
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's shadow of the bytes written: an eighth of them, fresh pages of its own
  constexpr long kShadowPages = long(kBytes / 8 / 4096);
#else
  constexpr long kShadowPages = 0;
#endif
  CHECK(after - before < 16 + kShadowPages);  // 2047 pages written
  CHECK(first_page == 1);
}

TEST_CASE("a closed pipe on stdout is a write error, not a signal", "[robust]") {
  TempDir dir("pipe");
  int fds[2];
  REQUIRE(::pipe2(fds, O_CLOEXEC) == 0);  // else the child holds the read end open itself
  pid_t pid = Spawn({"render", "cosine_hemisphere", "--quality", "draft", "--quiet", "-o", "-"},
                    dir.path / "log.txt", fds[1]);
  ::close(fds[1]);
  char header[16];
  CHECK(::read(fds[0], header, sizeof header) > 0);
  ::close(fds[0]);
  int status = WaitFor(pid, 60);
  std::string message = ReadFile(dir.path / "log.txt");
  INFO(message);
  CHECK(status == 1);
  CHECK_THAT(message, Catch::StartsWith("error: ") && Catch::Contains("Broken pipe"));
}

TEST_CASE("MP4, GIF, PNG and SVG frames are byte-identical across runs and thread counts",
          "[robust]") {
  TempDir dir("determinism");
  const std::string common =
      "render cosine_hemisphere --quality draft --size 160x90 --fps 5 --quiet ";
  std::vector<std::string> gifs, mp4s;
  for (int threads : {1, 2, 3}) {
    std::string t = std::to_string(threads);
    CommandResult r = RunWarpreel(common + "--threads " + t + " -o " + t + ".gif --png-frames png" +
                                      t + " --svg-frames svg" + t,
                                  dir.path);
    INFO(r.output);
    REQUIRE(r.status == 0);
    gifs.push_back(ReadFile(dir.path / (t + ".gif")));
    CommandResult again = RunWarpreel(common + "--threads " + t + " -o " + t + ".mp4", dir.path);
    REQUIRE(again.status == 0);
    mp4s.push_back(ReadFile(dir.path / (t + ".mp4")));
  }
  CHECK(gifs[0].size() > 1000);
  CHECK(gifs[0] == gifs[1]);
  CHECK(gifs[0] == gifs[2]);
  CHECK(mp4s[0] == mp4s[1]);
  CHECK(mp4s[0] == mp4s[2]);
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir.path / "png1")) {
    std::string name = e.path().filename().string();
    std::string svg = name.substr(0, name.size() - 3) + "svg";
    INFO(name);
    CHECK(ReadFile(e.path()) == ReadFile(dir.path / "png2" / name));
    CHECK(ReadFile(e.path()) == ReadFile(dir.path / "png3" / name));
    CHECK(ReadFile(dir.path / "svg1" / svg) == ReadFile(dir.path / "svg3" / svg));
    ++frames;
  }
  CHECK(frames > 40);  // 8.5 s at 5 fps
  // A second run of the same command gives the same GIF
  REQUIRE(RunWarpreel(common + "--threads 2 -o again.gif", dir.path).status == 0);
  CHECK(ReadFile(dir.path / "again.gif") == gifs[0]);
}

TEST_CASE("extreme sizes: 1 point, 1 frame, 16x16, a million-point still", "[robust]") {
  TempDir dir("extreme");
  WriteFile(dir.path / "still.toml",
            "[points]\ncount = 1\n[[stage]]\nwarp = \"cosine_hemisphere\"\nhold = 0\n");
  CommandResult one = RunWarpreel("render still.toml --size 16x16 --quiet -o one.mp4", dir.path);
  INFO(one.output);
  CHECK(one.status == 0);
  CHECK_THAT(one.output, Catch::StartsWith("wrote one.mp4: 1 frames, 16x16 at 60 fps"));
  for (const char* out : {"one.gif", "one.webm", "one.y4m"}) {
    CommandResult r =
        RunWarpreel("render still.toml --size 16x16 --quiet -o " + std::string(out), dir.path);
    INFO(r.output);
    CHECK(r.status == 0);
  }
  CommandResult tiny = RunWarpreel(
      "render cosine_hemisphere --size 16x16 --fps 5 --count 1 --quiet -o tiny.mp4", dir.path);
  INFO(tiny.output);
  CHECK(tiny.status == 0);
  CommandResult million = RunWarpreel(
      "stage cosine_hemisphere --stage 3 --count 1000000 --size 320x180 -o million.png", dir.path);
  INFO(million.output);
  CHECK(million.status == 0);
  CHECK(fs::file_size(dir.path / "million.png") > 1000);
}

namespace {
struct Counted {
  static inline std::atomic<int> alive{0};
  int value = 0;
  Counted() { ++alive; }
  ~Counted() { --alive; }
};
struct MineTag;
struct OtherTag;
}  // namespace

TEST_CASE("a thread's own scratch is its own, and ends with the thread", "[robust]") {
  Counted& mine = warpreel::PerThread<Counted, MineTag>();
  mine.value = -1;
  const int before = Counted::alive;
  std::vector<std::thread> threads;
  std::atomic<int> fresh{0}, kept{0};
  for (int i = 1; i <= 4; ++i)
    threads.emplace_back([&, i] {
      Counted& own = warpreel::PerThread<Counted, MineTag>();
      fresh += own.value == 0;
      own.value = i;
      kept += &warpreel::PerThread<Counted, MineTag>() == &own && own.value == i;
      // another call site's is another object
      kept += &warpreel::PerThread<Counted, OtherTag>() != &own;
    });
  for (std::thread& t : threads) t.join();
  CHECK(fresh == 4);
  CHECK(kept == 8);
  CHECK(Counted::alive == before);  // the threads' objects went with them
  CHECK(&warpreel::PerThread<Counted, MineTag>() == &mine);
  CHECK(mine.value == -1);
}

TEST_CASE("a thread reserve runs tasks on its threads, then on new ones", "[robust]") {
  std::mutex mutex;
  std::set<std::thread::id> ids;
  std::atomic<int> ran{0};
  {
    warpreel::ThreadReserve reserve(2);
    std::vector<warpreel::ThreadReserve::Task> tasks;
    for (int i = 0; i < 3; ++i)
      tasks.push_back(reserve.run([&] {
        std::lock_guard lock(mutex);
        ids.insert(std::this_thread::get_id());
        ++ran;
      }));
    tasks[0].join();
    tasks[0].join();  // joining again is nothing
    for (warpreel::ThreadReserve::Task& t : tasks) t.join();
    CHECK(ran == 3);
    CHECK(ids.size() == 3);  // a thread a task
    CHECK(ids.count(std::this_thread::get_id()) == 0);
    // a task not joined by hand is joined when it goes
    { warpreel::ThreadReserve::Task later = reserve.run([&] { ++ran; }); }
    CHECK(ran == 4);
  }
  // a reserve whose threads are never used ends them
  { warpreel::ThreadReserve unused(3); }
  SUCCEED();
}
