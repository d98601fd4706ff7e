#include "app/options.h"

#include <charconv>
#include <limits>

#include <fmt/format.h>

#include "math/error.h"
#include "scene/load.h"

namespace warpreel {
namespace {

struct Preset {
  const char* name;
  int width, height, fps;
};
constexpr Preset kPresets[] = {
    {"draft", 854, 480, 15}, {"preview", 1280, 720, 30}, {"final", 1920, 1080, 60}, {"4k", 3840, 2160, 60}};

// WxH into w and h; an empty string, or what is wrong. from_chars, as sscanf's %d overflows.
std::string ParseSize(const std::string& text, int& w, int& h) {
  const char* end = text.data() + text.size();
  auto [after_w, ew] = std::from_chars(text.data(), end, w);
  if (ew != std::errc() || after_w == end || (*after_w != 'x' && *after_w != 'X'))
    return fmt::format("{}: expected WIDTHxHEIGHT, e.g. --size 1280x720", text);
  auto [after_h, eh] = std::from_chars(after_w + 1, end, h);
  if (eh != std::errc() || after_h != end) return fmt::format("{}: expected WIDTHxHEIGHT, e.g. --size 1280x720", text);
  if (w < 16 || h < 16 || w > 8192 || h > 8192) return fmt::format("{}: width and height must lie in [16, 8192]", text);
  return {};
}

// Beyond this a render would swap or be killed on an ordinary machine; refused unless --allow-huge.
constexpr double kHugeBytes = 4e9;

}  // namespace

void AddSceneOptions(CLI::App& cmd, SceneOptions& options, bool scene_required) {
  auto* scene = cmd.add_option("scene", options.scene,
                               "a .toml scene file or a built-in scene's name (warpreel list scenes)");
  if (scene_required) scene->required();
  else scene->capture_default_str();
  cmd.add_option("--set", options.sets, "override a scene value by its TOML path: --set stage.2.alpha_x=0.05")
      ->type_name("KEY=VALUE");
  cmd.add_option("--count", options.count, "number of points (same as --set points.count=N)")
      ->check(CLI::Range(1L, std::numeric_limits<long>::max()));
  cmd.add_option("--seed", options.seed, "seed of the point set (same as --set points.seed=N)")
      ->check(CLI::Range(0L, std::numeric_limits<long>::max()));
  cmd.add_flag("--allow-huge", options.allow_huge, "go ahead even when the estimate says it needs gigabytes or hours");
  cmd.add_option("--math", options.math,
                 "tex: typeset the $...$ of labels with latex and dvisvgm (cached); plain: draw "
                 "their TeX source as text")
      ->check(CLI::IsMember({"tex", "plain"}))
      ->capture_default_str();
}

std::shared_ptr<const LabelBook> TypesetSceneLabels(const Scene& scene,
                                                    const SceneOptions& options) {
  return std::make_shared<const LabelBook>(
      TypesetLabels(scene, options.math == "plain" ? MathMode::Plain : MathMode::Tex));
}

void AddFrameOptions(CLI::App& cmd, FrameOptions& options, const std::string& default_quality) {
  options.quality = default_quality;
  cmd.add_option("-q,--quality", options.quality, "draft 854x480@15, preview 1280x720@30, final 1920x1080@60, 4k 3840x2160@60")
      ->check(CLI::IsMember({"draft", "preview", "final", "4k"}))
      ->capture_default_str();
  // A bad --size is bad usage (exit 2), found before the scene is read
  cmd.add_option("--size", options.size, "frame size, overriding the preset")
      ->type_name("WxH")
      ->check(CLI::Validator(
          [](std::string& text) {
            int w, h;
            return ParseSize(text, w, h);
          },
          "WxH"));
  cmd.add_option("--fps", options.fps, "frames per second, overriding the preset")->check(CLI::Range(1, 240));
}

Scene LoadSceneFromOptions(const SceneOptions& options) {
  std::vector<std::string> sets = options.sets;
  if (options.count > 0) sets.push_back(fmt::format("points.count={}", options.count));
  if (options.seed >= 0) sets.push_back(fmt::format("points.seed={}", options.seed));
  return LoadScene(options.scene, sets, options.allow_huge);
}

FrameSize ResolveFrameSize(const FrameOptions& options) {
  FrameSize size{1920, 1080, 60};
  for (const Preset& p : kPresets)
    if (options.quality == p.name) size = {p.width, p.height, p.fps};
  if (!options.size.empty()) {
    int w = 0, h = 0;
    if (std::string problem = ParseSize(options.size, w, h); !problem.empty())
      throw UserError(fmt::format("--size {}", problem));
    size.width = w, size.height = h;
  }
  if (options.fps > 0) size.fps = options.fps;
  return size;
}

double EstimateMemory(const Scene& scene, const FrameSize& size, int threads, bool video) {
  double stages = 0;
  for (const Panel& panel : scene.panels) stages += static_cast<double>(panel.stages.size());
  double points = scene.count;
  // 4 doubles of u per point, a Vec3 per point and stage; per worker a frame's Dot (28 bytes) per
  // point, twice while sorted, its ARGB32 image and 3 converted frames (3 bytes a pixel at most)
  double uniforms = points * 32, samples = points * stages * 24;
  double per_thread = points * 56 + 13.0 * size.width * size.height;
  // x264 at preset medium peaks near 200 bytes a pixel (1.9 GB at 4k, measured), VP9 below that
  double encoder = video ? 200.0 * size.width * size.height : 0;
  return uniforms + samples + per_thread * threads + encoder;
}

void CheckMemory(const Scene& scene, const FrameSize& size, int threads, bool video, bool allow_huge) {
  double bytes = EstimateMemory(scene, size, threads, video);
  if (bytes > kHugeBytes && !allow_huge) {
    std::size_t stages = 0;
    for (const Panel& panel : scene.panels) stages += panel.stages.size();
    throw UserError(fmt::format("{} points through {} stage{} at {}x{} need about {:.1f} GB of memory; pass "
                                "--allow-huge to insist",
                                scene.count, stages, stages == 1 ? "" : "s", size.width, size.height, bytes / 1e9));
  }
}

}  // namespace warpreel
