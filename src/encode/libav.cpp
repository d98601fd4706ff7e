#include "encode/libav.h"

extern "C" {
#include <libavutil/opt.h>
}

#include <fmt/format.h>

namespace warpreel::av {

void OutputContextDeleter::operator()(AVFormatContext* f) const {
  if (f && f->oformat && !(f->oformat->flags & AVFMT_NOFILE)) avio_closep(&f->pb);
  avformat_free_context(f);
}

std::string ErrorString(int err) {
  char buffer[AV_ERROR_MAX_STRING_SIZE] = {};
  if (av_strerror(err, buffer, sizeof buffer) < 0) return fmt::format("libav error {}", err);
  return buffer;
}

int Check(int err, std::string_view what) {
  if (err < 0) throw EncodeError(fmt::format("{}: {}", what, ErrorString(err)));
  return err;
}

FramePtr AllocFrame(int width, int height, AVPixelFormat format) {
  FramePtr frame(av_frame_alloc());
  if (!frame) throw EncodeError("out of memory allocating a video frame");
  frame->width = width;
  frame->height = height;
  frame->format = format;
  Check(av_frame_get_buffer(frame.get(), 0), "allocating a video frame");
  return frame;
}

PacketPtr AllocPacket() {
  PacketPtr packet(av_packet_alloc());
  if (!packet) throw EncodeError("out of memory allocating a packet");
  return packet;
}

InputContextPtr OpenInput(const std::string& path) {
  AVFormatContext* raw = nullptr;
  Check(avformat_open_input(&raw, path.c_str(), nullptr, nullptr), fmt::format("opening {}", path));
  InputContextPtr input(raw);
  Check(avformat_find_stream_info(input.get(), nullptr), fmt::format("reading {}", path));
  return input;
}

int FindVideoStream(AVFormatContext* input, const std::string& path) {
  return Check(av_find_best_stream(input, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0),
               fmt::format("finding a video stream in {}", path));
}

void SetOption(void* object, const char* name, const std::string& value) {
  Check(av_opt_set(object, name, value.c_str(), AV_OPT_SEARCH_CHILDREN),
        fmt::format("setting {}={}", name, value));
}

void SetOption(void* object, const char* name, std::int64_t value) {
  Check(av_opt_set_int(object, name, value, AV_OPT_SEARCH_CHILDREN),
        fmt::format("setting {}={}", name, value));
}

}  // namespace warpreel::av
