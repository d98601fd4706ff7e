#pragma once
// The back-to-front order of a frame's points: by depth, then by id, as std::sort of the
// (depth, id) pairs gives it, in a few linear passes.
#include <bit>
#include <cstdint>
#include <vector>

namespace warpreel {

/// A depth as an unsigned key that orders as the depths do (-0 as +0, which compares equal to
/// it); a NaN is to be mapped to -inf before. (Inline: it is called for every point of every
/// frame.)
inline std::uint64_t KeyOfDepth(double depth) {
  if (depth == 0) depth = 0;
  const auto bits = std::bit_cast<std::uint64_t>(depth);
  constexpr std::uint64_t kSign = std::uint64_t{1} << 63;
  return bits & kSign ? ~bits : bits | kSign;
}

/// The ids 0 .. keys.size() - 1 sorted by (keys[id], id) into ids.
void SortByDepth(const std::vector<std::uint64_t>& keys, std::vector<int>& ids);

}  // namespace warpreel
