#include "encode/probe.h"

#include <functional>

#include <fmt/format.h>

extern "C" {
#include <libavutil/pixdesc.h>
}

#include "encode/libav.h"

namespace warpreel {
namespace {

/// Decodes every frame of the video stream of an opened input, until on_frame returns false.
void DecodeVideo(AVFormatContext* input, int stream_index, const std::string& path,
                 const std::function<bool(const AVFrame*)>& on_frame) {
  const AVCodecParameters* par = input->streams[stream_index]->codecpar;
  const AVCodec* decoder = avcodec_find_decoder(par->codec_id);
  if (!decoder)
    throw EncodeError(fmt::format("{}: no decoder for {}", path, avcodec_get_name(par->codec_id)));
  av::CodecContextPtr codec(avcodec_alloc_context3(decoder));
  if (!codec) throw EncodeError("out of memory allocating a decoder");
  av::Check(avcodec_parameters_to_context(codec.get(), par), "copying the decoder parameters");
  av::Check(avcodec_open2(codec.get(), decoder, nullptr),
            fmt::format("opening a decoder for {}", path));

  av::PacketPtr packet = av::AllocPacket();
  av::FramePtr frame(av_frame_alloc());
  if (!frame) throw EncodeError("out of memory allocating a frame");
  // Returns false once on_frame has had enough or the decoder is drained.
  auto receive = [&]() {
    for (;;) {
      const int err = avcodec_receive_frame(codec.get(), frame.get());
      if (err == AVERROR(EAGAIN)) return true;
      if (err == AVERROR_EOF) return false;
      av::Check(err, fmt::format("decoding {}", path));
      const bool more = on_frame(frame.get());
      av_frame_unref(frame.get());
      if (!more) return false;
    }
  };
  for (;;) {
    const int err = av_read_frame(input, packet.get());
    if (err == AVERROR_EOF) break;
    av::Check(err, fmt::format("reading {}", path));
    if (packet->stream_index == stream_index) {
      const int sent = avcodec_send_packet(codec.get(), packet.get());
      av_packet_unref(packet.get());
      av::Check(sent, fmt::format("decoding {}", path));
      if (!receive()) return;
    } else {
      av_packet_unref(packet.get());
    }
  }
  av::Check(avcodec_send_packet(codec.get(), nullptr), fmt::format("decoding {}", path));
  receive();
}

}  // namespace

VideoInfo ProbeVideo(const std::string& path, bool decode_frames) {
  av::InputContextPtr input = av::OpenInput(path);
  const int index = av::FindVideoStream(input.get(), path);
  const AVStream* stream = input->streams[index];
  const AVCodecParameters* par = stream->codecpar;

  VideoInfo info;
  info.codec = avcodec_get_name(par->codec_id);
  const char* pix_fmt = av_get_pix_fmt_name(static_cast<AVPixelFormat>(par->format));
  info.pix_fmt = pix_fmt ? pix_fmt : "unknown";
  info.width = par->width;
  info.height = par->height;
  const AVRational rate =
      stream->avg_frame_rate.num ? stream->avg_frame_rate : stream->r_frame_rate;
  info.fps = rate.den ? av_q2d(rate) : 0;
  info.color_space = av_color_space_name(par->color_space);
  if (stream->duration != AV_NOPTS_VALUE)
    info.duration_s = static_cast<double>(stream->duration) * av_q2d(stream->time_base);
  else if (input->duration != AV_NOPTS_VALUE)
    info.duration_s = static_cast<double>(input->duration) / AV_TIME_BASE;

  if (decode_frames) {
    DecodeVideo(input.get(), index, path, [&](const AVFrame*) { return ++info.frames, true; });
    return info;
  }
  av::PacketPtr packet = av::AllocPacket();
  for (;;) {
    const int err = av_read_frame(input.get(), packet.get());
    if (err == AVERROR_EOF) break;
    av::Check(err, fmt::format("reading {}", path));
    if (packet->stream_index == index) ++info.frames;
    av_packet_unref(packet.get());
  }
  return info;
}

std::vector<std::vector<std::uint8_t>> DecodeFramesRgb(const std::string& path, int max_frames) {
  av::InputContextPtr input = av::OpenInput(path);
  const int index = av::FindVideoStream(input.get(), path);
  std::vector<std::vector<std::uint8_t>> frames;
  if (max_frames == 0) return frames;
  av::SwsPtr sws;
  DecodeVideo(input.get(), index, path, [&](const AVFrame* f) {
    const auto format = static_cast<AVPixelFormat>(f->format);
    if (!sws) {
      sws.reset(sws_getContext(f->width, f->height, format, f->width, f->height, AV_PIX_FMT_RGB24,
                               SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, nullptr,
                               nullptr, nullptr));
      if (!sws)
        throw EncodeError(
            fmt::format("{}: cannot convert {} to RGB", path, av_get_pix_fmt_name(format)));
      const int space = f->colorspace == AVCOL_SPC_UNSPECIFIED ? SWS_CS_DEFAULT : f->colorspace;
      const int* table = sws_getCoefficients(space);
      sws_setColorspaceDetails(sws.get(), table, f->color_range == AVCOL_RANGE_JPEG, table, 1, 0,
                               1 << 16, 1 << 16);
    }
    std::vector<std::uint8_t>& rgb =
        frames.emplace_back(static_cast<std::size_t>(f->width) * f->height * 3);
    std::uint8_t* dst[] = {rgb.data()};
    const int stride[] = {f->width * 3};
    sws_scale(sws.get(), f->data, f->linesize, 0, f->height, dst, stride);
    return max_frames < 0 || static_cast<int>(frames.size()) < max_frames;
  });
  return frames;
}

}  // namespace warpreel
