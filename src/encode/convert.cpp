#include "encode/convert.h"
#include "encode/yuv.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include <fmt/format.h>

extern "C" {
#include <libavutil/buffer.h>
}

namespace warpreel {
namespace {

// Cairo's ARGB32 is a native-endian 0xAARRGGBB word, which is exactly libav's RGB32 (BGRA bytes
// on little-endian machines, ARGB on big-endian ones).
constexpr AVPixelFormat kCairoFormat = AV_PIX_FMT_RGB32;

void CheckFrame(const FrameView& frame, int width, int height) {
  if (!frame.data || frame.width != width || frame.height != height)
    throw EncodeError(fmt::format("frame is {}x{}, the video is {}x{}", frame.width, frame.height,
                                  width, height));
}

// Frames come from a pool: a 1080p frame is 3 MB, and allocating one per frame cost a page
// fault per 4 KiB on every frame. The encoder copies a frame in (x264 keeps its own pictures),
// so buffers return to the pool as fast as they are sent and the pool stays at the window's size.
class FramePool {
 public:
  FramePool(int width, int height, AVPixelFormat format) : width_(width), height_(height), format_(format) {
    chroma_w_ = format == AV_PIX_FMT_YUV420P ? width / 2 : width;
    chroma_h_ = format == AV_PIX_FMT_YUV420P ? height / 2 : height;
    luma_line_ = Align(width), chroma_line_ = Align(chroma_w_);
    // Padding after the last plane for SIMD readers that overshoot a row
    size_ = static_cast<std::size_t>(luma_line_) * height + 2 * static_cast<std::size_t>(chroma_line_) * chroma_h_ + 64;
    pool_ = av_buffer_pool_init(size_, av_buffer_alloc);
    if (!pool_) throw EncodeError("out of memory allocating a frame pool");
  }
  ~FramePool() { av_buffer_pool_uninit(&pool_); }  // freed when the last frame comes back
  FramePool(const FramePool&) = delete;
  FramePool& operator=(const FramePool&) = delete;

  av::FramePtr Get() {
    av::FramePtr frame(av_frame_alloc());
    if (!frame) throw EncodeError("out of memory allocating a video frame");
    frame->buf[0] = av_buffer_pool_get(pool_);
    if (!frame->buf[0]) throw EncodeError("out of memory allocating a video frame");
    frame->width = width_, frame->height = height_, frame->format = format_;
    std::uint8_t* base = frame->buf[0]->data;
    frame->data[0] = base;
    frame->data[1] = base + static_cast<std::ptrdiff_t>(luma_line_) * height_;
    frame->data[2] = frame->data[1] + static_cast<std::ptrdiff_t>(chroma_line_) * chroma_h_;
    frame->linesize[0] = luma_line_, frame->linesize[1] = frame->linesize[2] = chroma_line_;
    return frame;
  }

 private:
  static int Align(int n) { return (n + 63) / 64 * 64; }
  int width_, height_;
  AVPixelFormat format_;
  int chroma_w_, chroma_h_, luma_line_, chroma_line_;
  std::size_t size_;
  AVBufferPool* pool_ = nullptr;
};

class YuvConverter final : public FrameConverter {
 public:
  YuvConverter(int width, int height, AVPixelFormat format)
      : width_(width), height_(height), format_(format), pool_(width, height, format) {
    if (format != AV_PIX_FMT_YUV420P && format != AV_PIX_FMT_YUV444P)
      throw EncodeError("the YUV converter writes yuv420p or yuv444p");
  }

  PreparedFrame convert(const FrameView& frame) override {
    CheckFrame(frame, width_, height_);
    av::FramePtr out = pool_.Get();
    YuvPlanes planes;
    for (int k = 0; k < 3; ++k) planes.data[k] = out->data[k], planes.linesize[k] = out->linesize[k];
    if (format_ == AV_PIX_FMT_YUV420P)
      ArgbToYuv420(frame.data, frame.stride, width_, height_, planes, scratch_);
    else
      ArgbToYuv444(frame.data, frame.stride, width_, height_, planes);
    return PreparedFrame(std::make_unique<PreparedFrame::Impl>(std::move(out)));
  }

 private:
  int width_, height_;
  AVPixelFormat format_;
  FramePool pool_;
  std::vector<std::int32_t> scratch_;
};

class RgbConverter final : public FrameConverter {
 public:
  RgbConverter(int width, int height) : width_(width), height_(height) {}

  PreparedFrame convert(const FrameView& frame) override {
    CheckFrame(frame, width_, height_);
    av::FramePtr out = av::AllocFrame(width_, height_, kCairoFormat);
    const std::size_t row_bytes = static_cast<std::size_t>(width_) * 4;
    for (int y = 0; y < height_; ++y)
      std::memcpy(out->data[0] + static_cast<std::ptrdiff_t>(y) * out->linesize[0],
                  frame.data + static_cast<std::ptrdiff_t>(y) * frame.stride, row_bytes);
    return PreparedFrame(std::make_unique<PreparedFrame::Impl>(std::move(out)));
  }

 private:
  int width_, height_;
};

}  // namespace

std::unique_ptr<FrameConverter> MakeYuvConverter(int width, int height, AVPixelFormat format) {
  return std::make_unique<YuvConverter>(width, height, format);
}

std::unique_ptr<FrameConverter> MakeRgbConverter(int width, int height) {
  return std::make_unique<RgbConverter>(width, height);
}

void CheckEvenSize(int width, int height, std::string_view format) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw EncodeError(fmt::format(
        "{} needs an even width and height (4:2:0 chroma), got {}x{}; try --size {}x{}", format,
        width, height, std::max(2, width + width % 2), std::max(2, height + height % 2)));
}

}  // namespace warpreel
