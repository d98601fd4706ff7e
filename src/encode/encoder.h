#pragma once
// Video output: frames in Cairo's ARGB32 layout go in, in order; a file comes out.
// libav stays behind this header, in the encoder module (libwarpreel_encode.so, loaded on first
// use; see encode/module.h). Conversion runs on the render workers, each with its own
// FrameConverter; write() is called from one thread, in frame order.
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "pixels/damage.h"

namespace warpreel {

enum class VideoFormat { Mp4, Webm, Gif, Y4m };

/// The format an output path asks for by its extension ("-" is y4m on stdout), or nullopt.
std::optional<VideoFormat> VideoFormatFromPath(std::string_view path);
/// "mp4", "webm", "gif" or "y4m".
std::string_view VideoFormatName(VideoFormat f);

struct EncodeSettings {
  int width = 854, height = 480;  ///< even for yuv420p
  int fps = 15;
  int crf = -1;                   ///< -1: the format's default (23 for H.264, 32 for VP9)
  std::string preset = "medium";  ///< x264 preset; for VP9 mapped to cpu-used
  bool yuv444 = false;            ///< VP9 only: keep full-resolution chroma
  /// H.264 only: frames x264's rate control looks ahead (its macroblock tree); -1 for the
  /// preset's own (40 at medium). Memory at 1080p grows by about 7 MB a frame of it.
  int lookahead = -1;
  /// GIF only, paletteuse dither: none, bayer, heckbert, floyd_steinberg, sierra2, sierra2_4a
  std::string gif_dither = "sierra2_4a";
};

/// True when x264 keeps frames for its rate control's lookahead (the macroblock tree): at every
/// preset but ultrafast and superfast, unless lookahead is 0.
bool X264KeepsLookahead(const EncodeSettings& settings);

/// Encoder threads, fixed rather than one per core: x264 and libvpx output depends on the thread
/// count, and the same frames must give the same bytes on every machine. Three is what x264 picks
/// by itself on two cores (and so what ffmpeg's default gives the floor we are measured against):
/// at preset veryfast, 10k dots at 1080p rendered 1.27-1.33x the floor with two and 1.15-1.18x
/// with three (two interleaved runs of six rounds), about the same at ultrafast and medium, for
/// 15-35 MB more memory.
inline constexpr int kEncoderThreads = 3;

/// A frame as Cairo draws it: CAIRO_FORMAT_ARGB32 (native-endian 0xAARRGGBB), opaque.
struct FrameView {
  const std::uint8_t* data = nullptr;
  int stride = 0;
  int width = 0, height = 0;
  /// Where the frame may differ from its background (pixels/damage.h), or null: lets the YUV
  /// conversion skip the rest.
  const Damage* damage = nullptr;
};

/// A frame converted for the encoder (YUV planes, or RGB for the GIF palette). Opaque: the
/// encoder module derives its frames from Impl, and frees them through its virtual destructor.
class PreparedFrame {
 public:
  struct Impl {
    virtual ~Impl() = default;
    /// Another handle on the same frame, its pixels shared rather than copied.
    virtual std::unique_ptr<Impl> share() const = 0;
  };
  PreparedFrame() = default;
  explicit PreparedFrame(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
  Impl* impl() const { return impl_.get(); }
  /// The same frame again, to feed it once more (a held picture): the encoders only read it.
  PreparedFrame share() const { return impl_ ? PreparedFrame(impl_->share()) : PreparedFrame(); }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Converts frames on a worker thread; one per worker, not shared.
class FrameConverter {
 public:
  virtual ~FrameConverter() = default;
  virtual PreparedFrame convert(const FrameView& frame) = 0;
};

class VideoEncoder {
 public:
  /// Opens path for writing in the given format; throws EncodeError with libav's message.
  static std::unique_ptr<VideoEncoder> Open(const std::string& path, VideoFormat format,
                                            const EncodeSettings& settings);
  virtual ~VideoEncoder() = default;
  /// How many times the frames must be fed: 2 for GIF (the first pass builds the palette from
  /// our own RGB frames, the second encodes with it), 1 otherwise.
  virtual int passes() const { return 1; }
  /// A converter for the given pass (0-based); safe to call from any thread.
  virtual std::unique_ptr<FrameConverter> make_converter(int pass) const = 0;
  /// Feeds the next frame of the pass, in order.
  virtual void write(PreparedFrame frame, int pass) = 0;
  /// Ends a pass; after the last pass flushes the encoder and writes the trailer.
  virtual void end_pass(int pass) = 0;
};

/// Starts loading the video module on a thread of its own, for a command that will open a video:
/// the open waits for it (and reports a failure to load).
void PreloadEncodeModule();

/// A failed open, conversion or write; the message names the file and libav's reason. Thrown
/// inside the encoder module and caught outside it, so its type is visible across the boundary.
struct __attribute__((visibility("default"))) EncodeError : std::exception {
  explicit EncodeError(std::string m) : message(std::move(m)) {}
  const char* what() const noexcept override { return message.c_str(); }
  std::string message;
};

}  // namespace warpreel
