#include "encode/libav.h"

#include <sys/mman.h>

extern "C" {
#include <libavutil/imgutils.h>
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

namespace {

void Unmap(void* opaque, std::uint8_t* data) {
  munmap(data, reinterpret_cast<std::uintptr_t>(opaque));
}

}  // namespace

FramePtr AllocFrame(int width, int height, AVPixelFormat format) {
  FramePtr frame(av_frame_alloc());
  if (!frame) throw EncodeError("out of memory allocating a video frame");
  frame->width = width;
  frame->height = height;
  frame->format = format;
  // Each frame is a mapping of its own, returned to the kernel as soon as the encoder drops it.
  // From malloc, freed 3 MB frames stayed in glibc's per-thread arenas (its mmap threshold rises
  // after the first free), so the peak drifted with the scene's length and the threads'
  // interleaving: 160-200 MB at 1080p ultrafast, against 127-133 MB mapped, for the same CPU
  // time. The pages arrive zeroed, padding included, as malloc's fresh frames did.
  constexpr int kAlign = 64;  // rows and planes, as av_frame_get_buffer aligns them for AVX-512
  const int size =
      Check(av_image_get_buffer_size(format, width, height, kAlign), "sizing a video frame");
  const std::size_t bytes = std::size_t(size) + 4096;  // slack past the last row for SIMD reads
  void* base = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (base == MAP_FAILED) throw EncodeError("out of memory allocating a video frame");
  frame->buf[0] = av_buffer_create(static_cast<std::uint8_t*>(base), size, Unmap,
                                   reinterpret_cast<void*>(bytes), 0);
  if (!frame->buf[0]) {
    munmap(base, bytes);
    throw EncodeError("out of memory allocating a video frame");
  }
  Check(av_image_fill_arrays(frame->data, frame->linesize, static_cast<std::uint8_t*>(base), format,
                             width, height, kAlign),
        "laying out a video frame");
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
