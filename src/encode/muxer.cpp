#include "encode/muxer.h"

#include <fmt/format.h>

namespace warpreel {

void TagBt709(AVCodecContext* codec) {
  codec->color_primaries = AVCOL_PRI_BT709;
  codec->color_trc = AVCOL_TRC_BT709;
  codec->colorspace = AVCOL_SPC_BT709;
  codec->color_range = AVCOL_RANGE_MPEG;
  codec->chroma_sample_location = AVCHROMA_LOC_LEFT;
}

StreamMuxer::StreamMuxer(const StreamSpec& spec) : path_(spec.path), packet_(av::AllocPacket()) {
  AVFormatContext* raw = nullptr;
  av::Check(avformat_alloc_output_context2(&raw, nullptr, spec.muxer, spec.path.c_str()),
            fmt::format("creating a {} muxer for {}", spec.muxer, spec.path));
  format_.reset(raw);
  // No version strings, dates or random UIDs in the file: same frames, same bytes.
  format_->flags |= AVFMT_FLAG_BITEXACT;

  const AVCodec* encoder = avcodec_find_encoder_by_name(spec.encoder);
  if (!encoder)
    throw EncodeError(
        fmt::format("this libavcodec was built without the {} encoder", spec.encoder));
  codec_.reset(avcodec_alloc_context3(encoder));
  if (!codec_) throw EncodeError("out of memory allocating an encoder");
  codec_->width = spec.width;
  codec_->height = spec.height;
  codec_->pix_fmt = spec.pix_fmt;
  codec_->time_base = AVRational{1, spec.fps};
  codec_->framerate = AVRational{spec.fps, 1};
  codec_->sample_aspect_ratio = AVRational{1, 1};
  codec_->flags |= AV_CODEC_FLAG_BITEXACT;
  if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  if (spec.configure) spec.configure(codec_.get());
  av::Check(avcodec_open2(codec_.get(), encoder, nullptr),
            fmt::format("opening the {} encoder", spec.encoder));

  stream_ = avformat_new_stream(format_.get(), nullptr);
  if (!stream_) throw EncodeError("out of memory allocating a stream");
  stream_->time_base = codec_->time_base;  // a hint; the muxer may pick its own at the header
  stream_->avg_frame_rate = codec_->framerate;
  av::Check(avcodec_parameters_from_context(stream_->codecpar, codec_.get()),
            "copying the encoder parameters");

  if (spec.configure_muxer) spec.configure_muxer(format_.get());
  if (!(format_->oformat->flags & AVFMT_NOFILE))
    av::Check(avio_open(&format_->pb, spec.path.c_str(), AVIO_FLAG_WRITE),
              fmt::format("opening {} for writing", spec.path));
  av::Check(avformat_write_header(format_.get(), nullptr),
            fmt::format("writing the header of {}", spec.path));
  open_ = true;
}

StreamMuxer::~StreamMuxer() {
  // A file abandoned on an error still gets its trailer, whose bytes go nowhere useful: FFmpeg 5's
  // GIF muxer frees the packet it holds back only there (LeakSanitizer found it on a full disk)
  if (open_) av_write_trailer(format_.get());
}

void StreamMuxer::Send(AVFrame* frame) {
  frame->pts = next_pts_++;
  av::Check(avcodec_send_frame(codec_.get(), frame), "encoding a frame");
  Drain();
}

void StreamMuxer::Finish() {
  av::Check(avcodec_send_frame(codec_.get(), nullptr), "flushing the encoder");
  Drain();
  open_ = false;
  av::Check(av_write_trailer(format_.get()), fmt::format("finishing {}", path_));
  av::Check(avio_closep(&format_->pb), fmt::format("closing {}", path_));
}

void StreamMuxer::Drain() {
  AVPacket* packet = packet_.get();
  for (;;) {
    const int err = avcodec_receive_packet(codec_.get(), packet);
    if (err == AVERROR(EAGAIN) || err == AVERROR_EOF) return;
    av::Check(err, "encoding a frame");
    // Every packet holds one frame. Its duration is the gap to the next frame's rounded time, so
    // rounding to a coarse stream time base (GIF's 1/100 s) never accumulates.
    const AVRational from = codec_->time_base, to = stream_->time_base;
    const std::int64_t pts = packet->pts;
    av_packet_rescale_ts(packet, from, to);
    packet->duration = av_rescale_q(pts + 1, from, to) - av_rescale_q(pts, from, to);
    packet->stream_index = stream_->index;
    av::Check(av_interleaved_write_frame(format_.get(), packet),
              fmt::format("writing to {}", path_));
  }
}

}  // namespace warpreel
