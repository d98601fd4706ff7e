#pragma once
// The render pipeline: frames composed and rasterised on worker threads (one surface each),
// converted for the encoder there, and handed to it in order through a bounded window, so both
// cores stay busy and memory stays flat whatever the length of the scene.
#include <memory>
#include <optional>
#include <string>

#include "encode/encoder.h"
#include "render/labels.h"
#include "scene/scene.h"

namespace warpreel {

struct RenderJob {
  const Scene* scene = nullptr;
  std::shared_ptr<const LabelBook> labels;  ///< the scene's typeset labels (none: as written)
  int width = 1920, height = 1080, fps = 60;
  int first = 0, last = 0;  ///< frames [first, last)
  int threads = 2;
  std::optional<VideoFormat> format;  ///< no video when unset (frames only)
  std::string video_path;             ///< where the encoder writes (a temporary name)
  EncodeSettings encode;
  std::string png_dir, svg_dir;  ///< per-frame outputs, empty for none
  bool progress = false;         ///< draw a progress bar on stderr
};

struct RenderStats {
  int frames = 0;
  double seconds = 0;  ///< wall time
};

RenderStats RunRender(const RenderJob& job);

}  // namespace warpreel
