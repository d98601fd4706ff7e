#include "encode/encoder.h"

#include <fmt/format.h>

#include "encode/formats.h"
#include "encode/libav.h"
#include "encode/module.h"

namespace warpreel {

std::unique_ptr<VideoEncoder> OpenVideoEncoder(const std::string& path, VideoFormat format,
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
