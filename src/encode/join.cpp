#include "encode/join.h"

#include <algorithm>
#include <cstring>

#include <fmt/format.h>

#include "encode/encoder.h"
#include "encode/libav.h"

namespace warpreel {
namespace {

/// The muxer for the joined file: by the output's extension, else the first input's family.
const char* JoinMuxer(const std::string& output, const AVFormatContext* first) {
  if (const auto format = VideoFormatFromPath(output)) {
    if (*format == VideoFormat::Mp4) return "mp4";
    if (*format == VideoFormat::Webm) return "webm";
    throw EncodeError(
        fmt::format("cannot join into {}: only .mp4 and .webm can be joined "
                    "without re-encoding",
                    output));
  }
  const std::string_view demuxer = first->iformat->name;  // "mov,mp4,m4a,..." or "matroska,webm"
  if (demuxer.find("mp4") != std::string_view::npos) return "mp4";
  if (demuxer.find("webm") != std::string_view::npos) return "webm";
  throw EncodeError(fmt::format("cannot join {} files; only MP4 and WebM", demuxer));
}

/// The first parameter in which two segments differ, or an empty string.
std::string Difference(const AVStream* a, const AVStream* b) {
  const AVCodecParameters *p = a->codecpar, *q = b->codecpar;
  if (p->codec_id != q->codec_id)
    return fmt::format("codec {} vs {}", avcodec_get_name(p->codec_id),
                       avcodec_get_name(q->codec_id));
  if (p->width != q->width || p->height != q->height)
    return fmt::format("size {}x{} vs {}x{}", p->width, p->height, q->width, q->height);
  if (p->format != q->format) return "pixel format";
  if (p->profile != q->profile) return "codec profile";
  if (p->color_range != q->color_range || p->color_primaries != q->color_primaries ||
      p->color_trc != q->color_trc || p->color_space != q->color_space)
    return "colour tags";
  if (av_cmp_q(a->avg_frame_rate, b->avg_frame_rate) != 0 && a->avg_frame_rate.num &&
      b->avg_frame_rate.num)
    return fmt::format("frame rate {:.6g} vs {:.6g}", av_q2d(a->avg_frame_rate),
                       av_q2d(b->avg_frame_rate));
  if (p->extradata_size != q->extradata_size ||
      (p->extradata_size && std::memcmp(p->extradata, q->extradata, p->extradata_size) != 0))
    return "codec headers (encoder settings such as crf or preset)";
  return {};
}

}  // namespace

void JoinVideos(const std::vector<std::string>& inputs, const std::string& output) {
  if (inputs.empty()) throw EncodeError("nothing to join: no input files");
  av_log_set_level(AV_LOG_ERROR);
  av::InputContextPtr first = av::OpenInput(inputs[0]);
  const AVStream* reference = first->streams[av::FindVideoStream(first.get(), inputs[0])];
  const char* muxer = JoinMuxer(output, first.get());

  AVFormatContext* raw = nullptr;
  av::Check(avformat_alloc_output_context2(&raw, nullptr, muxer, output.c_str()),
            fmt::format("creating a {} muxer for {}", muxer, output));
  av::OutputContextPtr out(raw);
  out->flags |= AVFMT_FLAG_BITEXACT;
  if (std::string_view(muxer) == "mp4") av::SetOption(out->priv_data, "movflags", "+faststart");
  AVStream* stream = avformat_new_stream(out.get(), nullptr);
  if (!stream) throw EncodeError("out of memory allocating a stream");
  av::Check(avcodec_parameters_copy(stream->codecpar, reference->codecpar),
            "copying the stream parameters");
  stream->codecpar->codec_tag = 0;  // let the output container pick its own tag
  stream->time_base = reference->time_base;
  stream->avg_frame_rate = reference->avg_frame_rate;
  av::Check(avio_open(&out->pb, output.c_str(), AVIO_FLAG_WRITE),
            fmt::format("opening {} for writing", output));
  av::Check(avformat_write_header(out.get(), nullptr),
            fmt::format("writing the header of {}", output));

  av::PacketPtr packet = av::AllocPacket();
  std::int64_t offset = 0;  // where the next segment starts, in the output's time base
  // Our frames sit at multiples of 1/fps. Counting in frames and rounding once to the output's
  // time base puts every joined frame where the single render put it: adding rounded segment
  // ends drifts in a coarse base (WebM's 1 ms holds 1/15 s as 66 or 67).
  const AVRational rate =
      reference->avg_frame_rate.num ? reference->avg_frame_rate : reference->r_frame_rate;
  const bool by_frame = rate.num > 0 && rate.den > 0;
  const AVRational frame = by_frame ? av_inv_q(rate) : AVRational{1, 1};
  std::int64_t frames_before = 0, end_frame = 0;  // frames of the segments already written
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    av::InputContextPtr opened = i == 0 ? nullptr : av::OpenInput(inputs[i]);
    AVFormatContext* segment = i == 0 ? first.get() : opened.get();
    const int index = av::FindVideoStream(segment, inputs[i]);
    const AVStream* in = segment->streams[index];
    if (const std::string diff = Difference(reference, in); !diff.empty())
      throw EncodeError(
          fmt::format("cannot join {} after {}: their {} differ", inputs[i], inputs[0], diff));
    std::int64_t start = in->start_time;  // the first presented frame, 0 for our renders
    std::int64_t end = offset;
    for (;;) {
      const int err = av_read_frame(segment, packet.get());
      if (err == AVERROR_EOF) break;
      av::Check(err, fmt::format("reading {}", inputs[i]));
      if (packet->stream_index != index) {
        av_packet_unref(packet.get());
        continue;
      }
      if (start == AV_NOPTS_VALUE) start = packet->pts;
      if (packet->pts != AV_NOPTS_VALUE) packet->pts -= start;
      if (packet->dts != AV_NOPTS_VALUE) packet->dts -= start;
      if (by_frame && packet->pts != AV_NOPTS_VALUE) {
        // In frames of the joined video, then rounded once into the output's time base
        const auto to_output = [&](std::int64_t t) {
          return av_rescale_q(av_rescale_q(t, in->time_base, frame) + frames_before, frame,
                              stream->time_base);
        };
        const std::int64_t f = av_rescale_q(packet->pts, in->time_base, frame) + frames_before;
        if (packet->dts != AV_NOPTS_VALUE) packet->dts = to_output(packet->dts);
        packet->pts = av_rescale_q(f, frame, stream->time_base);
        packet->duration = av_rescale_q(f + 1, frame, stream->time_base) - packet->pts;
        end_frame = std::max(end_frame, f + 1);
      } else {
        av_packet_rescale_ts(packet.get(), in->time_base, stream->time_base);
        if (packet->pts != AV_NOPTS_VALUE) packet->pts += offset;
        if (packet->dts != AV_NOPTS_VALUE) packet->dts += offset;
      }
      if (packet->pts != AV_NOPTS_VALUE) end = std::max(end, packet->pts + packet->duration);
      packet->stream_index = stream->index;
      packet->pos = -1;
      av::Check(av_interleaved_write_frame(out.get(), packet.get()),
                fmt::format("writing {} into {}", inputs[i], output));
    }
    offset = end;
    frames_before = end_frame;
  }
  av::Check(av_write_trailer(out.get()), fmt::format("finishing {}", output));
  av::Check(avio_closep(&out->pb), fmt::format("closing {}", output));
}

}  // namespace warpreel
