#include "app/options.h"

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

}  // namespace

void AddSceneOptions(CLI::App& cmd, SceneOptions& options, bool scene_required) {
  auto* scene = cmd.add_option("scene", options.scene,
                               "a .toml scene file or a built-in scene's name (warpreel list scenes)");
  if (scene_required) scene->required();
  else scene->capture_default_str();
  cmd.add_option("--set", options.sets, "override a scene value by its TOML path: --set stage.2.alpha_x=0.05")
      ->type_name("KEY=VALUE");
  cmd.add_option("--count", options.count, "number of points (same as --set points.count=N)")->check(CLI::PositiveNumber);
  cmd.add_option("--seed", options.seed, "seed of the point set (same as --set points.seed=N)")->check(CLI::NonNegativeNumber);
}

void AddFrameOptions(CLI::App& cmd, FrameOptions& options, const std::string& default_quality) {
  options.quality = default_quality;
  cmd.add_option("-q,--quality", options.quality, "draft 854x480@15, preview 1280x720@30, final 1920x1080@60, 4k 3840x2160@60")
      ->check(CLI::IsMember({"draft", "preview", "final", "4k"}))
      ->capture_default_str();
  cmd.add_option("--size", options.size, "frame size, overriding the preset")->type_name("WxH");
  cmd.add_option("--fps", options.fps, "frames per second, overriding the preset")->check(CLI::Range(1, 240));
}

Scene LoadSceneFromOptions(const SceneOptions& options) {
  std::vector<std::string> sets = options.sets;
  if (options.count > 0) sets.push_back(fmt::format("points.count={}", options.count));
  if (options.seed >= 0) sets.push_back(fmt::format("points.seed={}", options.seed));
  return LoadScene(options.scene, sets);
}

FrameSize ResolveFrameSize(const FrameOptions& options) {
  FrameSize size{1920, 1080, 60};
  for (const Preset& p : kPresets)
    if (options.quality == p.name) size = {p.width, p.height, p.fps};
  if (!options.size.empty()) {
    int w = 0, h = 0;
    char x = 0, extra = 0;
    if (std::sscanf(options.size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
      throw UserError(fmt::format("--size {}: expected WIDTHxHEIGHT, e.g. --size 1280x720", options.size));
    if (w < 16 || h < 16 || w > 8192 || h > 8192)
      throw UserError(fmt::format("--size {}: width and height must lie in [16, 8192]", options.size));
    size.width = w, size.height = h;
  }
  if (options.fps > 0) size.fps = options.fps;
  return size;
}

}  // namespace warpreel
