// The pure parts of the encode API, compiled into warpreel itself and into the encoder module:
// naming a format from a path needs no libav.
#include <cmath>

#include "encode/compare.h"
#include "encode/encoder.h"

namespace warpreel {

std::optional<VideoFormat> VideoFormatFromPath(std::string_view path) {
  if (path == "-") return VideoFormat::Y4m;
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos) return std::nullopt;
  std::string ext(path.substr(dot + 1));
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (ext == "mp4") return VideoFormat::Mp4;
  if (ext == "webm") return VideoFormat::Webm;
  if (ext == "gif") return VideoFormat::Gif;
  if (ext == "y4m") return VideoFormat::Y4m;
  return std::nullopt;
}

std::string_view VideoFormatName(VideoFormat f) {
  switch (f) {
    case VideoFormat::Mp4:
      return "mp4";
    case VideoFormat::Webm:
      return "webm";
    case VideoFormat::Gif:
      return "gif";
    case VideoFormat::Y4m:
      return "y4m";
  }
  return "unknown";
}

bool X264KeepsLookahead(const EncodeSettings& settings) {
  if (settings.lookahead >= 0) return settings.lookahead > 0;
  // x264's presets: rc-lookahead 0 at these two, 10 to 60 at the others
  return settings.preset != "ultrafast" && settings.preset != "superfast";
}

double PsnrFromMse(double mse) {
  return mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : VideoComparison::kInf;
}

}  // namespace warpreel
