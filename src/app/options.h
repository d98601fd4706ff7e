#pragma once
// Options shared by the subcommands that draw a scene: the scene, --set, --count, --seed, and the
// quality presets (as Manim's) with --size/--fps overrides.
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "render/labels.h"
#include "scene/scene.h"

namespace warpreel {

struct SceneOptions {
  std::string scene = "cosine_hemisphere";
  std::vector<std::string> sets;
  long count = 0;  ///< 0: the scene's own
  long seed = -1;  ///< -1: the scene's own
  bool allow_huge = false;  ///< --allow-huge: lift the limits on points, memory and render time
  std::string math = "tex";  ///< --math: "tex" typesets $...$, "plain" draws the TeX source
};

struct FrameOptions {
  std::string quality = "final";
  std::string size;  ///< WxH
  int fps = 0;
};

void AddSceneOptions(CLI::App& cmd, SceneOptions& options, bool scene_required);
void AddFrameOptions(CLI::App& cmd, FrameOptions& options, const std::string& default_quality);

/// Loads the scene with --count/--seed turned into --set overrides.
Scene LoadSceneFromOptions(const SceneOptions& options);

/// The scene's labels with math typeset as --math says, before anything is written: a machine
/// without TeX, or math TeX rejects, is a UserError here.
std::shared_ptr<const LabelBook> TypesetSceneLabels(const Scene& scene,
                                                    const SceneOptions& options);

struct FrameSize {
  int width, height, fps;
};
/// The preset's size and fps with --size/--fps applied; throws UserError on bad values.
FrameSize ResolveFrameSize(const FrameOptions& options);

/// Bytes a render holds at once: the uniforms, every stage's samples, per worker thread the dots
/// of a frame being composed and the frames waiting for the encoder, and the encoder's own
/// frames (its lookahead) when a video is written.
double EstimateMemory(const Scene& scene, const FrameSize& size, int threads, bool video);
/// Refuses, naming the estimate, a render that would need more memory than is sane, unless
/// allow_huge.
void CheckMemory(const Scene& scene, const FrameSize& size, int threads, bool video, bool allow_huge);

}  // namespace warpreel
