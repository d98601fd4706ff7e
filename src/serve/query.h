#pragma once
// The query strings of `warpreel serve`'s API, checked strictly: every key known, every number
// whole and finite, every size and count bounded. Scene values travel as --set strings, so the
// scene loader checks them exactly as it checks the command line.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace warpreel::serve {

/// A request's query parameters, repeated keys kept.
using QueryParams = std::multimap<std::string, std::string>;

/// The page draws at the preview preset: 1280x720, 30 frames per second.
inline constexpr int kFps = 30;
inline constexpr int kWidth = 1280, kHeight = 720;
/// The most points one request may draw; `warpreel render` goes further.
inline constexpr int kMaxPoints = 200'000;
/// The most pixels one picture may have (a 4k frame).
inline constexpr long kMaxPixels = 3840L * 2160L;

/// What a picture, stats or command request asks for.
struct ViewQuery {
  std::vector<std::string> sets;  ///< KEY=VALUE overrides, in order
  int frame = 0;                  ///< the animation frame at kFps, when stage is not given
  int panel = 0;                  ///< 0-based
  std::optional<int> stage;       ///< 0-based: the still of this stage, as `warpreel stage`
  int width = kWidth, height = kHeight;
};

/// The query of a request target ("/path?a=1&b=2"), percent-decoded, '+' a space (as forms send
/// it). Split at the first '=' only: cpp-httplib keeps the text after the last, which would turn
/// set=stage.2.alpha_x=0.1 into 0.1. Throws UserError on a malformed escape.
QueryParams ParseQueryString(std::string_view target);

/// Throws UserError naming the first key not in allowed, or a key other than `set` given twice.
void RejectUnknownParams(const QueryParams& params, std::span<const std::string_view> allowed);

/// Reads set, frame, panel, stage, w and h (only the keys present; range checks against the
/// scene come later, in LoadViewScene).
ViewQuery ParseViewQuery(const QueryParams& params);

/// The scene with the query's overrides, and the query checked against it (frame, panel,
/// stage in range, point count within kMaxPoints); throws UserError.
Scene LoadViewScene(const std::string& scene_arg, const ViewQuery& query);

/// Seconds of frame f.
inline double FrameTime(int f) {
  return static_cast<double>(f) / kFps;
}

/// The argument as a POSIX shell would need it: bare when safe, else in single quotes.
std::string ShellQuote(std::string_view arg);

}  // namespace warpreel::serve
