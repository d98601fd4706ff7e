#include "encode/convert.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <fmt/format.h>

extern "C" {
#include <libavutil/opt.h>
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
      : width_(width), height_(height), format_(format), sws_(sws_alloc_context()) {
    if (!sws_) throw EncodeError("out of memory allocating a colour converter");
    SwsContext* s = sws_.get();
    av::SetOption(s, "srcw", std::int64_t{width});
    av::SetOption(s, "srch", std::int64_t{height});
    av::SetOption(s, "src_format", std::int64_t{kCairoFormat});
    av::SetOption(s, "dstw", std::int64_t{width});
    av::SetOption(s, "dsth", std::int64_t{height});
    av::SetOption(s, "dst_format", std::int64_t{format});
    // BITEXACT: the same bytes on every CPU, whichever SIMD path swscale picks. FULL_CHR_H_INP:
    // compute chroma from every pixel, then filter it to the sited position (the default would
    // average pixel pairs, which sites chroma between them).
    av::SetOption(
        s, "sws_flags",
        std::int64_t{SWS_BILINEAR | SWS_ACCURATE_RND | SWS_BITEXACT | SWS_FULL_CHR_H_INP});
    if (format == AV_PIX_FMT_YUV420P) {
      // Luma grid / 256: chroma on the left luma column, halfway between two luma rows.
      av::SetOption(s, "dst_h_chr_pos", std::int64_t{0});
      av::SetOption(s, "dst_v_chr_pos", std::int64_t{128});
    }
    av::Check(sws_init_context(s, nullptr, nullptr), "setting up the colour converter");
    // BT.709 for the destination matrix (RGB -> YUV uses the destination table); RGB is full
    // range, YUV limited (16-235 luma), as players expect from an H.264 file tagged bt709/tv.
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    av::Check(sws_setColorspaceDetails(s, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16),
              "setting the BT.709 colour matrix");
  }

  PreparedFrame convert(const FrameView& frame) override {
    CheckFrame(frame, width_, height_);
    av::FramePtr out = av::AllocFrame(width_, height_, format_);
    const std::uint8_t* src[] = {frame.data};
    const int stride[] = {frame.stride};
    av::Check(sws_scale(sws_.get(), src, stride, 0, height_, out->data, out->linesize),
              "converting a frame to YUV");
    return PreparedFrame(std::make_unique<PreparedFrame::Impl>(std::move(out)));
  }

 private:
  int width_, height_;
  AVPixelFormat format_;
  av::SwsPtr sws_;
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
  // Workers make their converters at once; swscale fills process-wide tables on its first setup,
  // so setups go one at a time rather than trusting each version of that code to be reentrant.
  static std::mutex setup;
  std::lock_guard lock(setup);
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
