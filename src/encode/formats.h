#pragma once
// Private to src/encode: one opener per output format, chosen by VideoEncoder::Open.
#include <memory>
#include <string>

#include "encode/encoder.h"

namespace warpreel {

/// Encoder threads, fixed rather than one per core: x264 and libvpx output depends on the thread
/// count, and the same frames must give the same bytes on every machine. Three is what x264 picks
/// by itself on two cores (and so what ffmpeg's default gives the floor we are measured against):
/// at preset veryfast, 10k dots at 1080p rendered 1.27-1.33x the floor with two and 1.15-1.18x
/// with three (two interleaved runs of six rounds), about the same at ultrafast and medium, for
/// 15-35 MB more memory.
inline constexpr int kEncoderThreads = 3;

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
