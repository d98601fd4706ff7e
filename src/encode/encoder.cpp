#include "encode/encoder.h"

#include <fmt/format.h>

#include "encode/formats.h"
#include "encode/libav.h"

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

PreparedFrame::PreparedFrame() = default;
PreparedFrame::PreparedFrame(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
PreparedFrame::PreparedFrame(PreparedFrame&&) noexcept = default;
PreparedFrame& PreparedFrame::operator=(PreparedFrame&&) noexcept = default;
PreparedFrame::~PreparedFrame() = default;

std::unique_ptr<VideoEncoder> VideoEncoder::Open(const std::string& path, VideoFormat format,
                                                 const EncodeSettings& settings) {
  if (settings.fps <= 0)
    throw EncodeError(fmt::format("fps must be positive, got {}", settings.fps));
  if (settings.width <= 0 || settings.height <= 0)
    throw EncodeError(
        fmt::format("video size must be positive, got {}x{}", settings.width, settings.height));
  // libav logs to stderr by default; our errors carry its message, so keep only the fatal ones.
  av_log_set_level(AV_LOG_ERROR);
  switch (format) {
    case VideoFormat::Mp4:
    case VideoFormat::Webm:
      return OpenCodecEncoder(path, format, settings);
    case VideoFormat::Gif:
      return OpenGifEncoder(path, settings);
    case VideoFormat::Y4m:
      return OpenY4mWriter(path, settings);
  }
  throw EncodeError("unknown video format");
}

}  // namespace warpreel
