#pragma once
// Decoded frames side by side: the PSNR of an encode against our lossless frames (`warpreel
// bench`) and the frame-for-frame identity of joined segments and a single render (tests).
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace warpreel {

/// One decoded frame, its planes packed without padding: Y, U, V (as the decoder gives them),
/// or one RGB24 plane.
struct DecodedFrame {
  std::int64_t pts = 0;  ///< presentation time in the stream's time base
  double time_s = 0;     ///< the same in seconds
  int width = 0, height = 0;
  std::string pix_fmt;  ///< "yuv420p", "yuv444p", "rgb24"
  std::vector<std::vector<std::uint8_t>> planes;
  std::vector<std::array<int, 2>> plane_size;  ///< width and height of each plane
};

/// Reads a video's frames one at a time in presentation order, so memory stays one frame
/// whatever the length (pull-style, so that two videos can be read in lockstep).
class VideoReader {
 public:
  /// The decoder, inside the encoder module.
  struct Impl {
    virtual ~Impl() = default;
    virtual bool next(DecodedFrame& frame) = 0;
  };
  /// Opens path; with rgb the frames are converted to RGB24 by the file's colour tags (as a
  /// player shows them), otherwise they stay in the decoder's planar YUV. Throws EncodeError.
  explicit VideoReader(const std::string& path, bool rgb = false);
  /// Decodes the next frame into frame; false at the end of the stream.
  bool next(DecodedFrame& frame) { return impl_->next(frame); }

 private:
  std::unique_ptr<Impl> impl_;
};

/// The decoder behind a VideoReader.
std::unique_ptr<VideoReader::Impl> OpenVideoReader(const std::string& path, bool rgb);

inline VideoReader::VideoReader(const std::string& path, bool rgb) : impl_(OpenVideoReader(path, rgb)) {}

/// What decoding two videos side by side found.
struct VideoComparison {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::int64_t frames_a = 0, frames_b = 0;
  std::int64_t differing_frames = 0;   ///< compared frames with at least one different sample
  std::int64_t first_difference = -1;  ///< index of the first such frame
  bool same_layout = true;             ///< every frame the same size and pixel format
  bool same_timestamps = true;         ///< every compared frame presented at the same time
  int max_difference = 0;              ///< largest |a - b| of one 8-bit sample
  double psnr = kInf;                  ///< over every sample of every plane; inf when equal
  double psnr_y = kInf;                ///< the first plane alone (luma, or all of RGB24)
};

/// Decodes a and b in lockstep and compares them sample by sample (in their own YUV, or both
/// converted to RGB24 with rgb). Frames past the shorter video count in frames_a/b only.
VideoComparison CompareVideos(const std::string& a, const std::string& b, bool rgb = false);

/// 10 log10(255^2 / mse) for 8-bit samples; inf for mse = 0.
double PsnrFromMse(double mse);

}  // namespace warpreel
