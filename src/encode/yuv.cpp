#include "encode/yuv.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace warpreel {
namespace {

constexpr int kShift = 16;

constexpr std::int32_t Fixed(double v) {
  return static_cast<std::int32_t>(v * (1 << kShift) + (v < 0 ? -0.5 : 0.5));
}

// BT.709: Y' = 0.2126 R' + 0.7152 G' + 0.0722 B'; Cb = (B' - Y') / 1.8556; Cr = (R' - Y') / 1.5748;
// scaled from full-range 8-bit RGB to 219 (luma) and 224 (chroma) steps.
constexpr double kR = 0.2126, kG = 0.7152, kB = 0.0722;
constexpr double kLuma = 219.0 / 255.0, kChroma = 224.0 / 255.0;
constexpr std::int32_t kYr = Fixed(kR * kLuma), kYg = Fixed(kG * kLuma), kYb = Fixed(kB * kLuma);
// Each chroma row sums to zero, so a grey of any level has Cb = Cr = 128 exactly
constexpr std::int32_t kCbR = Fixed(-kR / 1.8556 * kChroma), kCbG = Fixed(-kG / 1.8556 * kChroma),
                       kCbB = -(kCbR + kCbG);
constexpr std::int32_t kCrG = Fixed(-kG / 1.5748 * kChroma), kCrB = Fixed(-kB / 1.5748 * kChroma),
                       kCrR = -(kCrG + kCrB);

// Pixels are read as native-endian 0xAARRGGBB words, so the channels are shifts and masks (no
// byte shuffles) and the loops vectorize on 32-bit lanes. The hot loops are also compiled for
// AVX2 (32-bit multiplies in one instruction) and picked at load time; integer arithmetic makes
// every version give the same bytes.
#define WARPREEL_SIMD_CLONES __attribute__((target_clones("avx2", "default")))

inline std::int32_t Red(std::uint32_t p) { return static_cast<std::int32_t>((p >> 16) & 0xff); }
inline std::int32_t Green(std::uint32_t p) { return static_cast<std::int32_t>((p >> 8) & 0xff); }
inline std::int32_t Blue(std::uint32_t p) { return static_cast<std::int32_t>(p & 0xff); }

inline std::uint8_t Clamp8(std::int32_t v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

WARPREEL_SIMD_CLONES
void LumaRow(const std::uint32_t* __restrict src, int width, std::uint8_t* __restrict y) {
  constexpr std::int32_t offset = (16 << kShift) + (1 << (kShift - 1));
  for (int x = 0; x < width; ++x) {
    std::uint32_t p = src[x];
    y[x] = static_cast<std::uint8_t>((kYr * Red(p) + kYg * Green(p) + kYb * Blue(p) + offset) >> kShift);
  }
}

// Per column, each channel of four rows weighted 1 3 3 1
WARPREEL_SIMD_CLONES
void VerticalSums(const std::uint32_t* __restrict r0, const std::uint32_t* __restrict r1,
                  const std::uint32_t* __restrict r2, const std::uint32_t* __restrict r3, int width,
                  std::int32_t* __restrict vr, std::int32_t* __restrict vg, std::int32_t* __restrict vb) {
  for (int x = 0; x < width; ++x) {
    std::uint32_t a = r0[x], b = r1[x], c = r2[x], d = r3[x];
    vr[x] = Red(a) + 3 * (Red(b) + Red(c)) + Red(d);
    vg[x] = Green(a) + 3 * (Green(b) + Green(c)) + Green(d);
    vb[x] = Blue(a) + 3 * (Blue(b) + Blue(c)) + Blue(d);
  }
}

// Chroma sample i sits on luma column 2i: columns 2i-1, 2i, 2i+1, stored at +1 offsets in v*.
// Total weight 8 (down) x 4 (across) = 32 = 2^5.
WARPREEL_SIMD_CLONES
void ChromaRow(const std::int32_t* __restrict vr, const std::int32_t* __restrict vg,
               const std::int32_t* __restrict vb, int chroma_width, std::uint8_t* __restrict cb,
               std::uint8_t* __restrict cr) {
  constexpr int shift = kShift + 5;
  constexpr std::int32_t offset = (128 << shift) + (1 << (shift - 1));
  for (int i = 0; i < chroma_width; ++i) {
    int c = 2 * i + 1;
    std::int32_t r = vr[c - 1] + 2 * vr[c] + vr[c + 1];
    std::int32_t g = vg[c - 1] + 2 * vg[c] + vg[c + 1];
    std::int32_t b = vb[c - 1] + 2 * vb[c] + vb[c + 1];
    cb[i] = Clamp8((kCbR * r + kCbG * g + kCbB * b + offset) >> shift);
    cr[i] = Clamp8((kCrR * r + kCrG * g + kCrB * b + offset) >> shift);
  }
}

WARPREEL_SIMD_CLONES
void ChromaRow444(const std::uint32_t* __restrict src, int width, std::uint8_t* __restrict cb,
                  std::uint8_t* __restrict cr) {
  constexpr std::int32_t offset = (128 << kShift) + (1 << (kShift - 1));
  for (int x = 0; x < width; ++x) {
    std::uint32_t p = src[x];
    std::int32_t r = Red(p), g = Green(p), b = Blue(p);
    cb[x] = Clamp8((kCbR * r + kCbG * g + kCbB * b + offset) >> kShift);
    cr[x] = Clamp8((kCrR * r + kCrG * g + kCrB * b + offset) >> kShift);
  }
}

const std::uint32_t* Row(const std::uint8_t* argb, int stride, int height, int y) {
  return reinterpret_cast<const std::uint32_t*>(argb + static_cast<std::ptrdiff_t>(std::clamp(y, 0, height - 1)) * stride);
}

std::uint8_t* PlaneRow(const YuvPlanes& out, int plane, int y) {
  return out.data[plane] + static_cast<std::ptrdiff_t>(y) * out.linesize[plane];
}

}  // namespace

void ArgbToYuv420(const std::uint8_t* argb, int stride, int width, int height, const YuvPlanes& out,
                  std::vector<std::int32_t>& scratch) {
  scratch.resize(static_cast<std::size_t>(3) * (width + 2));
  std::int32_t* vr = scratch.data();
  std::int32_t* vg = vr + width + 2;
  std::int32_t* vb = vg + width + 2;
  // One pass down the picture, two rows at a time, while the four rows chroma reads are in cache
  for (int j = 0; j < height / 2; ++j) {
    LumaRow(Row(argb, stride, height, 2 * j), width, PlaneRow(out, 0, 2 * j));
    LumaRow(Row(argb, stride, height, 2 * j + 1), width, PlaneRow(out, 0, 2 * j + 1));
    VerticalSums(Row(argb, stride, height, 2 * j - 1), Row(argb, stride, height, 2 * j),
                 Row(argb, stride, height, 2 * j + 1), Row(argb, stride, height, 2 * j + 2), width, vr + 1, vg + 1,
                 vb + 1);
    // Column -1 and column width repeat the edge columns
    vr[0] = vr[1], vg[0] = vg[1], vb[0] = vb[1];
    vr[width + 1] = vr[width], vg[width + 1] = vg[width], vb[width + 1] = vb[width];
    ChromaRow(vr, vg, vb, width / 2, PlaneRow(out, 1, j), PlaneRow(out, 2, j));
  }
}

void ArgbToYuv444(const std::uint8_t* argb, int stride, int width, int height, const YuvPlanes& out) {
  for (int y = 0; y < height; ++y) {
    const std::uint32_t* src = Row(argb, stride, height, y);
    LumaRow(src, width, PlaneRow(out, 0, y));
    ChromaRow444(src, width, PlaneRow(out, 1, y), PlaneRow(out, 2, y));
  }
}

}  // namespace warpreel
