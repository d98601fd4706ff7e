#pragma once
// Private to src/encode: one video stream encoded into one file, the flow of FFmpeg's
// doc/examples/mux.c without audio. Shared by MP4, WebM and the second pass of GIF.
#include <cstdint>
#include <functional>
#include <string>

#include "encode/libav.h"

namespace warpreel {

/// What StreamMuxer needs to open an encoder; configure sets codec options before avcodec_open2.
struct StreamSpec {
  std::string path;
  const char* muxer = nullptr;  ///< forced: the path is a temporary name like out.mp4.tmp-42
  const char* encoder = nullptr;
  AVPixelFormat pix_fmt = AV_PIX_FMT_NONE;
  int width = 0, height = 0, fps = 0;
  std::function<void(AVCodecContext*)> configure = nullptr;
  std::function<void(AVFormatContext*)> configure_muxer =
      nullptr;  ///< muxer options, before the header
};

/// Tags a codec context as BT.709, limited range, left-sited 4:2:0 chroma (what we convert to).
void TagBt709(AVCodecContext* codec);

/// An open encoder and muxer writing one stream; frames go in with pts = frame index.
class StreamMuxer {
 public:
  /// Opens the encoder, the file and writes the header; throws EncodeError.
  explicit StreamMuxer(const StreamSpec& spec);
  ~StreamMuxer();
  StreamMuxer(const StreamMuxer&) = delete;
  StreamMuxer& operator=(const StreamMuxer&) = delete;
  /// Encodes the next frame (its pts is set here) and writes the packets that come out.
  void Send(AVFrame* frame);
  /// Flushes the encoder, writes the trailer and closes the file.
  void Finish();
  /// The output context, for muxer options that are read at the trailer.
  AVFormatContext* format() const { return format_.get(); }
  /// Frames sent so far.
  std::int64_t frames() const { return next_pts_; }

 private:
  void Drain();

  std::string path_;
  av::OutputContextPtr format_;
  av::CodecContextPtr codec_;
  av::PacketPtr packet_;
  AVStream* stream_ = nullptr;
  std::int64_t next_pts_ = 0;
  bool open_ = false;  ///< the header is written and the trailer is not
};

}  // namespace warpreel
