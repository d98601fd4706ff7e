#include "encode/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

extern "C" {
#include <libavutil/pixdesc.h>
}

#include "encode/libav.h"

namespace warpreel {

namespace {

struct AvVideoReader final : VideoReader::Impl {
  AvVideoReader(const std::string& path, bool rgb);
  bool next(DecodedFrame& out) override;

  std::string path;
  bool rgb = false;
  av::InputContextPtr input;
  int stream = -1;
  AVRational time_base{1, 1};
  av::CodecContextPtr codec;
  av::PacketPtr packet = av::AllocPacket();
  av::FramePtr frame{av_frame_alloc()};
  av::SwsPtr sws;
  bool flushed = false;

  /// Copies (or converts) the decoded frame into out.
  void Export(DecodedFrame& out) {
    const AVFrame* f = frame.get();
    const auto format = static_cast<AVPixelFormat>(f->format);
    out.width = f->width;
    out.height = f->height;
    out.pts = f->best_effort_timestamp == AV_NOPTS_VALUE ? f->pts : f->best_effort_timestamp;
    out.time_s = static_cast<double>(out.pts) * av_q2d(time_base);
    if (rgb) {
      if (!sws) {
        // The same conversion as DecodeFramesRgb: the file's own matrix and range.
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
      out.pix_fmt = "rgb24";
      out.planes.resize(1);
      out.plane_size = {{f->width * 3, f->height}};
      out.planes[0].resize(static_cast<std::size_t>(f->width) * 3 * f->height);
      std::uint8_t* dst[] = {out.planes[0].data()};
      const int stride[] = {f->width * 3};
      sws_scale(sws.get(), f->data, f->linesize, 0, f->height, dst, stride);
      return;
    }
    const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(format);
    if (!desc || !(desc->flags & AV_PIX_FMT_FLAG_PLANAR) || desc->comp[0].depth != 8)
      throw EncodeError(fmt::format("{}: {} is not 8-bit planar YUV; compare in RGB instead", path,
                                    desc ? desc->name : "unknown"));
    out.pix_fmt = desc->name;
    const int planes = av_pix_fmt_count_planes(format);
    out.planes.resize(planes);
    out.plane_size.resize(planes);
    for (int p = 0; p < planes; ++p) {
      const bool chroma = p == 1 || p == 2;
      const int w = chroma ? AV_CEIL_RSHIFT(f->width, desc->log2_chroma_w) : f->width;
      const int h = chroma ? AV_CEIL_RSHIFT(f->height, desc->log2_chroma_h) : f->height;
      out.plane_size[p] = {w, h};
      out.planes[p].resize(static_cast<std::size_t>(w) * h);
      for (int y = 0; y < h; ++y)
        std::memcpy(out.planes[p].data() + static_cast<std::size_t>(y) * w,
                    f->data[p] + static_cast<std::ptrdiff_t>(y) * f->linesize[p], w);
    }
  }
};

AvVideoReader::AvVideoReader(const std::string& file, bool want_rgb) {
  AvVideoReader& d = *this;
  d.path = file;
  d.rgb = want_rgb;
  if (!d.frame) throw EncodeError("out of memory allocating a frame");
  av_log_set_level(AV_LOG_ERROR);
  d.input = av::OpenInput(path);
  d.stream = av::FindVideoStream(d.input.get(), path);
  const AVStream* stream = d.input->streams[d.stream];
  d.time_base = stream->time_base;
  const AVCodec* decoder = avcodec_find_decoder(stream->codecpar->codec_id);
  if (!decoder)
    throw EncodeError(
        fmt::format("{}: no decoder for {}", path, avcodec_get_name(stream->codecpar->codec_id)));
  d.codec.reset(avcodec_alloc_context3(decoder));
  if (!d.codec) throw EncodeError("out of memory allocating a decoder");
  av::Check(avcodec_parameters_to_context(d.codec.get(), stream->codecpar),
            "copying the decoder parameters");
  d.codec->pkt_timebase = stream->time_base;
  av::Check(avcodec_open2(d.codec.get(), decoder, nullptr),
            fmt::format("opening a decoder for {}", path));
}

bool AvVideoReader::next(DecodedFrame& out) {
  AvVideoReader& d = *this;
  for (;;) {
    const int got = avcodec_receive_frame(d.codec.get(), d.frame.get());
    if (got >= 0) {
      d.Export(out);
      av_frame_unref(d.frame.get());
      return true;
    }
    if (got == AVERROR_EOF) return false;
    if (got != AVERROR(EAGAIN)) av::Check(got, fmt::format("decoding {}", d.path));
    if (d.flushed) return false;
    // The decoder wants input: the next packet of our stream, or the flush at the end.
    const int read = av_read_frame(d.input.get(), d.packet.get());
    if (read == AVERROR_EOF) {
      av::Check(avcodec_send_packet(d.codec.get(), nullptr), fmt::format("decoding {}", d.path));
      d.flushed = true;
      continue;
    }
    av::Check(read, fmt::format("reading {}", d.path));
    if (d.packet->stream_index == d.stream) {
      const int sent = avcodec_send_packet(d.codec.get(), d.packet.get());
      av_packet_unref(d.packet.get());
      av::Check(sent, fmt::format("decoding {}", d.path));
    } else {
      av_packet_unref(d.packet.get());
    }
  }
}

}  // namespace

std::unique_ptr<VideoReader::Impl> OpenVideoReader(const std::string& path, bool rgb) {
  return std::make_unique<AvVideoReader>(path, rgb);
}

VideoComparison CompareVideos(const std::string& a, const std::string& b, bool rgb) {
  VideoReader ra(a, rgb), rb(b, rgb);
  VideoComparison c;
  DecodedFrame fa, fb;
  double sse = 0, sse_y = 0, samples = 0, samples_y = 0;
  bool more_a = ra.next(fa), more_b = rb.next(fb);
  for (; more_a && more_b; more_a = ra.next(fa), more_b = rb.next(fb)) {
    const std::int64_t index = c.frames_a;
    ++c.frames_a, ++c.frames_b;
    // Times agree to a microsecond: the two files may store them in different time bases.
    if (std::abs(fa.time_s - fb.time_s) > 1e-6) c.same_timestamps = false;
    if (fa.width != fb.width || fa.height != fb.height || fa.pix_fmt != fb.pix_fmt ||
        fa.plane_size != fb.plane_size) {
      c.same_layout = false;
      ++c.differing_frames;
      if (c.first_difference < 0) c.first_difference = index;
      continue;
    }
    bool differs = false;
    for (std::size_t p = 0; p < fa.planes.size(); ++p) {
      const std::vector<std::uint8_t>&pa = fa.planes[p], &pb = fb.planes[p];
      double plane_sse = 0;
      int worst = 0;
      for (std::size_t i = 0; i < pa.size(); ++i) {
        const int diff = int(pa[i]) - int(pb[i]);
        plane_sse += double(diff * diff);
        worst = std::max(worst, std::abs(diff));
      }
      differs = differs || worst > 0;
      c.max_difference = std::max(c.max_difference, worst);
      sse += plane_sse;
      samples += static_cast<double>(pa.size());
      if (p == 0) sse_y += plane_sse, samples_y += static_cast<double>(pa.size());
    }
    if (differs) {
      ++c.differing_frames;
      if (c.first_difference < 0) c.first_difference = index;
    }
  }
  // Whatever is left of the longer video still counts.
  for (; more_a; more_a = ra.next(fa)) ++c.frames_a;
  for (; more_b; more_b = rb.next(fb)) ++c.frames_b;
  if (samples > 0) c.psnr = PsnrFromMse(sse / samples);
  if (samples_y > 0) c.psnr_y = PsnrFromMse(sse_y / samples_y);
  return c;
}

}  // namespace warpreel
