#pragma once
// The pointwise test of a warp's pdf against its map, the seed's own tool ("to check for that we
// have to find its local distortion via Jacobian determinant"): r(u) = pdf(x(u)) |J(u)| over a
// grid of u and random u. Constant 1: the pdf and the map agree; a constant integer k: the map
// is k-to-1 and its pdf right (the fold-over: 2); anything else: the pdf does not match the map.
#include <array>
#include <cstdint>
#include <string>

#include "warps/warp.h"

namespace warpreel {

struct PointwiseResult {
  int points = 0;   ///< where the ratio was taken
  int skipped = 0;  ///< where the differences straddle a branch of the map (not trusted)
  double min_ratio = 0, max_ratio = 0;
  int multiplicity = 0;  ///< k when the ratio is the constant integer k, else 0
  bool agrees = false;   ///< the ratio is a constant integer at every point
  double worst = 0;      ///< the largest |r - k| / k (k the nearest integer to the median)
  std::array<double, 4> worst_u{};
  bool exact = false;  ///< the Jacobian came from the warp's own derivatives
  std::string verdict;
};

/// `grid` x `grid` midpoints of u (grid^3 in 3D) and `random` independent u from seed, at params.
/// The tolerance is 1e-9 where the Jacobian is exact, 1e-5 (or the points' own error estimate)
/// where it comes from differences, or the warp's own density_tolerance() when that is larger.
PointwiseResult PointwiseTest(const Warp& warp, const WarpParams& params, int grid = 48,
                              int random = 4096, std::uint64_t seed = 1);

}  // namespace warpreel
