// The encoder module's one exported function (see encode/module.h).
#include "encode/module.h"

#include "encode/join.h"

namespace warpreel {
namespace {

std::unique_ptr<VideoEncoder> OpenEncoder(const std::string& path, VideoFormat format, const EncodeSettings& settings) {
  return OpenVideoEncoder(path, format, settings);
}

const EncodeApi kApi{
    .version = kEncodeApiVersion,
    .open_encoder = &OpenEncoder,
    .probe_video = &ProbeVideo,
    .decode_frames_rgb = &DecodeFramesRgb,
    .join_videos = &JoinVideos,
    .open_video_reader = &OpenVideoReader,
    .compare_videos = &CompareVideos,
};

}  // namespace
}  // namespace warpreel

extern "C" __attribute__((visibility("default"))) const warpreel::EncodeApi* warpreel_encode_api() {
  return &warpreel::kApi;
}
