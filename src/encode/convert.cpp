#include "encode/convert.h"
#include "encode/yuv.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include <fmt/format.h>

extern "C" {
#include <libavutil/frame.h>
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

class YuvConverter final : public FrameConverter {
 public:
  YuvConverter(int width, int height, AVPixelFormat format)
      : width_(width), height_(height), format_(format) {
    if (format != AV_PIX_FMT_YUV420P && format != AV_PIX_FMT_YUV444P)
      throw EncodeError("the YUV converter writes yuv420p or yuv444p");
  }

  PreparedFrame convert(const FrameView& frame) override {
    CheckFrame(frame, width_, height_);
    // Every byte of every row is written below, so the buffer may be a reused one (av::AllocFrame).
    // An AVBufferPool of malloc'd frames, tried before, made x264's output differ in the second
    // of two encodes in one process, depending on the working directory (the heap's layout),
    // with the same input bytes and zeroed padding; cause not found. These are page-aligned
    // mappings, zero outside the rows for good, and the tests of identical bytes hold.
    // A reused buffer's history is the damage of the frame last converted into it: where that
    // left the background's codes and this frame is background too, nothing is written again.
    Damage* history = nullptr;
    av::FramePtr out = av::AllocFrame(width_, height_, format_, /*reuse=*/true, &history);
    YuvPlanes planes;
    for (int k = 0; k < 3; ++k)
      planes.data[k] = out->data[k], planes.linesize[k] = out->linesize[k];
    previous_ = *history;
    history->known = false;  // until the conversion below has finished
    if (format_ == AV_PIX_FMT_YUV420P) {
      ArgbToYuv420(frame.data, frame.stride, width_, height_, planes, scratch_, YuvPath::Fastest,
                   frame.damage, &previous_);
      if (frame.damage) *history = *frame.damage;
    } else {
      ArgbToYuv444(frame.data, frame.stride, width_, height_, planes);
    }
    return MakePreparedFrame(std::move(out));
  }

 private:
  int width_, height_;
  AVPixelFormat format_;
  std::vector<std::uint32_t> scratch_;
  Damage previous_;  // a copy: its tiles' storage is reused from frame to frame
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
    return MakePreparedFrame(std::move(out));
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
