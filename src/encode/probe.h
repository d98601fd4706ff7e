#pragma once
// Reading back what we wrote: stream parameters and frame counts for tests and `warpreel join`.
#include <cstdint>
#include <string>
#include <vector>

namespace warpreel {

/// What a video file holds, as libavformat (and, if asked, libavcodec) reads it.
struct VideoInfo {
  std::string codec;    ///< libavcodec's name: "h264", "vp9", "gif"
  std::string pix_fmt;  ///< "yuv420p", "bgra", ...
  int width = 0, height = 0;
  std::int64_t frames = 0;  ///< packets of the video stream, or decoded frames
  double duration_s = 0;    ///< the stream's duration, else the container's
  double fps = 0;           ///< average frame rate
  std::string color_space;  ///< "bt709", or "unknown" when untagged
};

/// Opens path and reads all packets of its video stream; with decode_frames, decodes them and
/// counts the frames that come out instead (what `ffprobe -count_frames` reports). Throws
/// EncodeError.
VideoInfo ProbeVideo(const std::string& path, bool decode_frames = false);

/// The first max_frames frames of path (all if negative), decoded to packed RGB24 rows using the
/// file's own colour matrix and range; for comparing what a player would show.
std::vector<std::vector<std::uint8_t>> DecodeFramesRgb(const std::string& path,
                                                       int max_frames = -1);

}  // namespace warpreel
