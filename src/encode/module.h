#pragma once
// The encoder module: everything that needs libav (encoding, decoding, remuxing) is built into
// libwarpreel_encode.so, which warpreel loads the first time it writes or reads a video. libav
// pulls in some 130 shared libraries (every codec FFmpeg was built with); loading them took
// about 0.2 s of every start, which `warpreel stage`, `check` and `list` no longer pay.
// libavfilter, with 30 more, is loaded by the first GIF only (src/encode/gif_encoder.cpp).
//
// The module exports one function, warpreel_encode_api, returning this table; warpreel's own
// definitions of the encode API (src/encode/loader.cpp) call through it. Both sides are built
// from this tree by one compiler, so C++ types cross the boundary as they are.
#include <memory>
#include <string>
#include <vector>

#include "encode/compare.h"
#include "encode/encoder.h"
#include "encode/probe.h"

namespace warpreel {

/// Bumped whenever this table or a type it passes changes.
inline constexpr int kEncodeApiVersion = 1;

struct EncodeApi {
  int version = kEncodeApiVersion;
  std::unique_ptr<VideoEncoder> (*open_encoder)(const std::string&, VideoFormat, const EncodeSettings&);
  VideoInfo (*probe_video)(const std::string&, bool);
  std::vector<std::vector<std::uint8_t>> (*decode_frames_rgb)(const std::string&, int);
  void (*join_videos)(const std::vector<std::string>&, const std::string&);
  std::unique_ptr<VideoReader::Impl> (*open_video_reader)(const std::string&, bool);
  VideoComparison (*compare_videos)(const std::string&, const std::string&, bool);
};

/// Inside the module: VideoEncoder::Open's implementation.
std::unique_ptr<VideoEncoder> OpenVideoEncoder(const std::string& path, VideoFormat format,
                                               const EncodeSettings& settings);

/// The module's file name, and the name of the function it exports.
inline constexpr const char* kEncodeModuleFile = "libwarpreel_encode.so";
inline constexpr const char* kEncodeApiSymbol = "warpreel_encode_api";

}  // namespace warpreel
