// YUV4MPEG2: a text header, then "FRAME\n" and the three planes of each frame. No libav muxer,
// so "-" can be a pipe; the planes come from the same converter as the MP4 path, so
// `warpreel render -o - | ffmpeg -i - -c:v libx264 ...` encodes exactly what our MP4 would.
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "encode/convert.h"
#include "encode/formats.h"

namespace warpreel {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != stdout) std::fclose(f);
  }
};

class Y4mWriter final : public VideoEncoder {
 public:
  Y4mWriter(const std::string& path, const EncodeSettings& settings)
      : path_(path), width_(settings.width), height_(settings.height) {
    CheckEvenSize(width_, height_, "Y4M (4:2:0)");
    file_.reset(path == "-" ? stdout : std::fopen(path.c_str(), "wb"));
    if (!file_)
      throw EncodeError(fmt::format("opening {} for writing: {}", path, std::strerror(errno)));
    // C420mpeg2 is left-sited chroma, as H.264 assumes; y4m has no field for the matrix, so an
    // encoder reading this needs -colorspace bt709 -color_primaries bt709 -color_trc bt709 to
    // tag its output as ours is.
    const std::string header = fmt::format(
        "YUV4MPEG2 W{} H{} F{}:1 Ip A1:1 C420mpeg2 XYSCSS=420MPEG2 XCOLORRANGE=LIMITED\n", width_,
        height_, settings.fps);
    Put(header.data(), header.size());
  }

  std::unique_ptr<FrameConverter> make_converter(int) const override {
    return MakeYuvConverter(width_, height_, AV_PIX_FMT_YUV420P);
  }

  void write(PreparedFrame frame, int) override {
    const AVFrame* f = FrameOf(frame);
    if (!f || f->format != AV_PIX_FMT_YUV420P)
      throw EncodeError("frame was not prepared by this encoder's converter");
    Put("FRAME\n", 6);
    for (int plane = 0; plane < 3; ++plane) {
      const int w = plane ? width_ / 2 : width_, h = plane ? height_ / 2 : height_;
      for (int y = 0; y < h; ++y)
        Put(f->data[plane] + static_cast<std::ptrdiff_t>(y) * f->linesize[plane],
            static_cast<std::size_t>(w));
    }
  }

  void end_pass(int) override {
    if (std::fflush(file_.get()) != 0) Fail();
    if (file_.get() != stdout && std::fclose(file_.release()) != 0) Fail();
  }

 private:
  void Put(const void* data, std::size_t size) {
    if (std::fwrite(data, 1, size, file_.get()) != size) Fail();
  }
  [[noreturn]] void Fail() const {
    throw EncodeError(
        fmt::format("writing {}: {}", path_ == "-" ? "stdout" : path_, std::strerror(errno)));
  }

  std::string path_;
  int width_, height_;
  std::unique_ptr<std::FILE, FileCloser> file_;
};

}  // namespace

std::unique_ptr<VideoEncoder> OpenY4mWriter(const std::string& path,
                                            const EncodeSettings& settings) {
  return std::make_unique<Y4mWriter>(path, settings);
}

}  // namespace warpreel
