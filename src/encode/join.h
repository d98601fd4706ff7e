#pragma once
// Concatenating segments rendered with --frames A:B into one video, without re-encoding.
#include <string>
#include <vector>

namespace warpreel {

/// Remuxes the video packets of inputs, in order, into output (each segment starts where the
/// previous one ended). The inputs must be MP4 or WebM files with identical codec parameters, as
/// independent renders of one scene with the same settings are; throws EncodeError otherwise.
/// The output's container follows its extension, else the first input's.
void JoinVideos(const std::vector<std::string>& inputs, const std::string& output);

}  // namespace warpreel
