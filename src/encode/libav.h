#pragma once
// Private to src/encode: the libav headers, one owning pointer per libav handle, and the one place
// a libav error code becomes an EncodeError. Never include this from a public header.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <string>
#include <string_view>

#include "encode/encoder.h"
#include "pixels/damage.h"

namespace warpreel::av {

struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
/// Closes the file (if the muxer opened one) and frees the context.
struct OutputContextDeleter {
  void operator()(AVFormatContext* f) const;
};
struct InputContextDeleter {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using OutputContextPtr = std::unique_ptr<AVFormatContext, OutputContextDeleter>;
using InputContextPtr = std::unique_ptr<AVFormatContext, InputContextDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

/// libav's message for an error code (av_strerror; av_err2str is a C99 compound literal).
std::string ErrorString(int err);

/// Returns err when it is not negative; otherwise throws EncodeError("<what>: <libav message>").
int Check(int err, std::string_view what);

/// A frame with its own buffer of the given size and format, zeroed where nothing has written.
/// reuse: the buffer may be one an earlier frame of this size dropped, for a caller that
/// rewrites every byte of every row (and nothing past them) each time. history (with reuse):
/// set to the buffer's own record of what its last writer left in it, which travels with the
/// buffer from frame to frame and which that caller keeps true; not known for a fresh buffer.
FramePtr AllocFrame(int width, int height, AVPixelFormat format, bool reuse = false,
                    Damage** history = nullptr);

/// A packet, or throws.
PacketPtr AllocPacket();

/// Opens a file for reading with its stream info; throws EncodeError naming the path.
InputContextPtr OpenInput(const std::string& path);

/// The index of the best video stream of an opened input, or throws.
int FindVideoStream(AVFormatContext* input, const std::string& path);

/// Sets an option on a libav object (searching its children, e.g. a codec's private options).
void SetOption(void* object, const char* name, const std::string& value);
void SetOption(void* object, const char* name, std::int64_t value);

}  // namespace warpreel::av

namespace warpreel {

/// What a FrameConverter hands to the encoder: one frame in the encoder's pixel format.
struct AvPreparedFrame final : PreparedFrame::Impl {
  explicit AvPreparedFrame(av::FramePtr f) : frame(std::move(f)) {}
  std::unique_ptr<Impl> share() const override {
    av::FramePtr copy(av_frame_clone(frame.get()));  // new references to the same buffers
    if (!copy) throw EncodeError("out of memory sharing a frame");
    return std::make_unique<AvPreparedFrame>(std::move(copy));
  }
  av::FramePtr frame;
};

inline PreparedFrame MakePreparedFrame(av::FramePtr frame) {
  return PreparedFrame(std::make_unique<AvPreparedFrame>(std::move(frame)));
}

/// The frame a converter of this module prepared, or null.
inline AVFrame* FrameOf(const PreparedFrame& prepared) {
  auto* held = dynamic_cast<AvPreparedFrame*>(prepared.impl());
  return held ? held->frame.get() : nullptr;
}

}  // namespace warpreel
