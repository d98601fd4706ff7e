#pragma once
// Cairo ARGB32 (opaque) to planar Y'CbCr, BT.709 matrix, limited range (16-235 luma, 16-240
// chroma), in integer arithmetic: the same bytes on every CPU and compiler. 4:2:0 chroma is sited
// as H.264 and MPEG-2 assume (on the left luma column, halfway between two luma rows) and
// filtered as swscale's bilinear filter does at that siting: [1 2 1]/4 across, [1 3 3 1]/8 down,
// edges repeated. Replaces swscale on the hot path, where its exact-rounding generic scaler cost
// 4-5 ms a 1080p frame; a test holds the two within one code value.
//
// Coefficients are 15-bit and channel sums 16-bit, so that an AVX2 path can multiply-add channel
// pairs in one instruction (pmaddwd); the portable path computes the same integers one by one.
#include <cstdint>
#include <vector>

#include "pixels/damage.h"

namespace warpreel {

struct YuvPlanes {
  std::uint8_t* data[3] = {nullptr, nullptr, nullptr};
  int linesize[3] = {0, 0, 0};
};

/// Which code computes the conversion: the fastest this CPU runs (AVX-512 and AVX2 where it has
/// them), the AVX2 code alone (as a CPU without AVX-512 runs it), or the portable loops. All give
/// the same bytes; tests compare them.
enum class YuvPath { Fastest, Avx2, Portable };

/// width and height even. scratch is reused between calls (one per thread). With damage known
/// for this size, only the pixels near its dirty tiles are converted, and the rest gets the
/// background's code values: the same bytes, as long as the clean tiles hold the background.
/// previous: the damage of the frame this function last converted into out, with the same size
/// and planes (a reused buffer), or null; where neither it nor damage marks a tile, out already
/// holds the background's codes and is left as it is.
void ArgbToYuv420(const std::uint8_t* argb, int stride, int width, int height, const YuvPlanes& out,
                  std::vector<std::uint32_t>& scratch, YuvPath path = YuvPath::Fastest,
                  const Damage* damage = nullptr, const Damage* previous = nullptr);

/// Full-resolution chroma, no filtering.
void ArgbToYuv444(const std::uint8_t* argb, int stride, int width, int height,
                  const YuvPlanes& out);

/// True when YuvPath::Fastest runs the AVX2 code on this CPU.
bool YuvHasSimd();

}  // namespace warpreel
