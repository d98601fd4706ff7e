#include "encode/libav.h"

#include <sys/mman.h>

#include <memory>
#include <mutex>
#include <utility>
#include <vector>

extern "C" {
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
}

#include <fmt/format.h>

#include "pixels/pages.h"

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

/// A frame buffer: its mapping and the record its writer keeps of what it holds.
struct Mapping {
  std::uint8_t* data = nullptr;
  std::size_t bytes = 0;
  bool reuse = false;
  std::unique_ptr<Damage> history = std::make_unique<Damage>();  // not known: a fresh mapping
};

/// Frame buffers, each a mapping of its own, and the ones the encoder has dropped kept for reuse
/// (up to kKeep per size). Our converters rewrite every byte of a frame's rows and nothing writes
/// past them, so a reused buffer holds exactly the bytes of a fresh, zeroed mapping: the padding
/// and the slack stay zero forever.
class FrameBuffers {
 public:
  static FrameBuffers& Instance() {
    static FrameBuffers* buffers = new FrameBuffers;  // never destroyed: frames may outlive main
    return *buffers;
  }

  std::unique_ptr<Mapping> take(std::size_t bytes, bool reuse) {
    if (reuse) {
      std::lock_guard lock(mutex_);
      for (auto it = kept_.begin(); it != kept_.end(); ++it)
        if ((*it)->bytes == bytes) {
          std::unique_ptr<Mapping> mapping = std::move(*it);
          kept_.erase(it);
          return mapping;
        }
    }
    void* data = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (data == MAP_FAILED) throw EncodeError("out of memory allocating a video frame");
    (void)PopulatePages(data, bytes);  // every row is written before the encoder reads it
    auto mapping = std::make_unique<Mapping>();
    mapping->data = static_cast<std::uint8_t*>(data), mapping->bytes = bytes;
    mapping->reuse = reuse;
    return mapping;
  }

  void give(std::unique_ptr<Mapping> mapping) {
    if (mapping->reuse) {
      std::lock_guard lock(mutex_);
      if (kept_.size() < kKeep) {
        kept_.push_back(std::move(mapping));
        return;
      }
    }
    munmap(mapping->data, mapping->bytes);
  }

 private:
  // Enough for the frames a render has in flight at once, so that none waits on a fresh mapping
  static constexpr std::size_t kKeep = 12;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Mapping>> kept_;
};

void Release(void* opaque, std::uint8_t*) {
  FrameBuffers::Instance().give(std::unique_ptr<Mapping>(static_cast<Mapping*>(opaque)));
}

}  // namespace

FramePtr AllocFrame(int width, int height, AVPixelFormat format, bool reuse, Damage** history) {
  FramePtr frame(av_frame_alloc());
  if (!frame) throw EncodeError("out of memory allocating a video frame");
  frame->width = width;
  frame->height = height;
  frame->format = format;
  // Mapped rather than from malloc: freed 3 MB frames stayed in glibc's per-thread arenas (its
  // mmap threshold rises after the first free), so the peak drifted with the scene's length and
  // the threads' interleaving, 160-200 MB at 1080p ultrafast; a fresh mapping per frame held it
  // at 133 MB but cost ~1 ms of page faults a frame, which reuse avoids.
  constexpr int kAlign = 64;  // rows and planes, as av_frame_get_buffer aligns them for AVX-512
  const int size =
      Check(av_image_get_buffer_size(format, width, height, kAlign), "sizing a video frame");
  const std::size_t bytes = std::size_t(size) + 4096;  // slack past the last row for SIMD reads
  std::unique_ptr<Mapping> mapping = FrameBuffers::Instance().take(bytes, reuse);
  std::uint8_t* data = mapping->data;
  if (history) *history = mapping->history.get();
  frame->buf[0] = av_buffer_create(data, size, Release, mapping.get(), 0);
  if (!frame->buf[0]) {
    FrameBuffers::Instance().give(std::move(mapping));
    throw EncodeError("out of memory allocating a video frame");
  }
  mapping.release();  // the buffer owns it now, and gives it back in Release
  Check(av_image_fill_arrays(frame->data, frame->linesize, data, format, width, height, kAlign),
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
