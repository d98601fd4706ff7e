#pragma once
// Private to src/encode: one opener per output format, chosen by VideoEncoder::Open.
#include <memory>
#include <string>

#include "encode/encoder.h"

namespace warpreel {

/// H.264 in MP4 or VP9 in WebM.
std::unique_ptr<VideoEncoder> OpenCodecEncoder(const std::string& path, VideoFormat format,
                                               const EncodeSettings& settings);
/// A looping GIF with one palette built from all frames (two passes).
std::unique_ptr<VideoEncoder> OpenGifEncoder(const std::string& path,
                                             const EncodeSettings& settings);
/// Raw 4:2:0 frames in a YUV4MPEG2 stream; "-" is stdout.
std::unique_ptr<VideoEncoder> OpenY4mWriter(const std::string& path,
                                            const EncodeSettings& settings);

}  // namespace warpreel
