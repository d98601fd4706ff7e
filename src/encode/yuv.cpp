#include "encode/yuv.h"

#include <algorithm>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#define WARPREEL_YUV_AVX2 1
#endif

#include "pixels/cpu.h"

namespace warpreel {
namespace {

constexpr int kShift = 15;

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
static_assert(kYg < 32768 && kCbB < 32768 && kCrR < 32768 && kCbG > -32768 && kCrG > -32768,
              "pmaddwd takes 16-bit coefficients");

constexpr std::int32_t kLumaOffset = (16 << kShift) + (1 << (kShift - 1));
// 4:2:0 chroma sums 32 pixels (8 down x 4 across), so 5 more bits come off
constexpr int kChromaShift = kShift + 5;
constexpr std::int32_t kChromaOffset = (128 << kChromaShift) + (1 << (kChromaShift - 1));
constexpr std::int32_t kChroma444Offset = (128 << kShift) + (1 << (kShift - 1));

// Pixels are native-endian 0xAARRGGBB words. Masked, a pixel's word holds B and R as two 16-bit
// halves, and shifted by 8 and masked, G and A: pmaddwd multiplies and adds such halves in one
// instruction, and sums of up to 32 pixels still fit each half (32 * 255 < 65536), so the
// vertical and horizontal chroma filters add whole words. The portable code does the same.
constexpr std::uint32_t kLowBytes = 0x00ff00ffu;
inline std::uint32_t BlueRed(std::uint32_t p) {
  return p & kLowBytes;
}
inline std::uint32_t GreenAlpha(std::uint32_t p) {
  return (p >> 8) & kLowBytes;
}
inline std::int32_t Low(std::uint32_t halves) {
  return static_cast<std::int32_t>(halves & 0xffff);
}
inline std::int32_t High(std::uint32_t halves) {
  return static_cast<std::int32_t>(halves >> 16);
}

inline std::int32_t Red(std::uint32_t p) {
  return static_cast<std::int32_t>((p >> 16) & 0xff);
}
inline std::int32_t Green(std::uint32_t p) {
  return static_cast<std::int32_t>((p >> 8) & 0xff);
}
inline std::int32_t Blue(std::uint32_t p) {
  return static_cast<std::int32_t>(p & 0xff);
}

inline std::uint8_t Clamp8(std::int32_t v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}

inline std::uint8_t Luma(std::uint32_t p) {
  return static_cast<std::uint8_t>((kYb * Blue(p) + kYg * Green(p) + kYr * Red(p) + kLumaOffset) >>
                                   kShift);
}

/// The column sums of four rows weighted 1 3 3 1: B,R and G,A halves, one word each per column.
struct ColumnSums {
  std::uint32_t* br;
  std::uint32_t* ga;
};

// --- portable ----------------------------------------------------------------------------------

// Columns [from, width) of a row pair: the luma of rows 1 and 2 and the sums of rows 0..3, in
// separate simple loops, which compilers vectorize for any target
void RowPair(const std::uint32_t* const rows[4], int from, int width, std::uint8_t* y0,
             std::uint8_t* y1, const ColumnSums& sums) {
  for (int x = from; x < width; ++x) y0[x] = Luma(rows[1][x]);
  for (int x = from; x < width; ++x) y1[x] = Luma(rows[2][x]);
  const std::uint32_t *r0 = rows[0], *r1 = rows[1], *r2 = rows[2], *r3 = rows[3];
  for (int x = from; x < width; ++x) {
    sums.br[x] = BlueRed(r0[x]) + 3 * (BlueRed(r1[x]) + BlueRed(r2[x])) + BlueRed(r3[x]);
    sums.ga[x] =
        GreenAlpha(r0[x]) + 3 * (GreenAlpha(r1[x]) + GreenAlpha(r2[x])) + GreenAlpha(r3[x]);
  }
}

/// Cb and Cr of one 4:2:0 sample from its filtered sums of 32 pixels' B,R and G,A halves.
inline void Chroma(std::uint32_t br, std::uint32_t ga, std::uint8_t& cb, std::uint8_t& cr) {
  const std::int32_t b = Low(br), r = High(br), g = Low(ga);
  cb = Clamp8((kCbB * b + kCbG * g + kCbR * r + kChromaOffset) >> kChromaShift);
  cr = Clamp8((kCrB * b + kCrG * g + kCrR * r + kChromaOffset) >> kChromaShift);
}

// Chroma sample i sits on luma column 2i and takes columns 2i-1, 2i, 2i+1 weighted 1 2 1; the
// sums start one column early (index = column + 1), with the edge columns repeated.
void ChromaRow(const ColumnSums& sums, int from, int chroma_width, std::uint8_t* cb,
               std::uint8_t* cr) {
  for (int i = from; i < chroma_width; ++i) {
    const int c = 2 * i + 1;
    Chroma(sums.br[c - 1] + 2 * sums.br[c] + sums.br[c + 1],
           sums.ga[c - 1] + 2 * sums.ga[c] + sums.ga[c + 1], cb[i], cr[i]);
  }
}

// --- AVX2 --------------------------------------------------------------------------------------
#ifdef WARPREEL_YUV_AVX2

/// Every 32-bit lane holds lo in its low and hi in its high 16 bits (pmaddwd's pairs).
WARPREEL_AVX2 inline __m256i Pair16(std::int32_t lo, std::int32_t hi) {
  return _mm256_set1_epi32(static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << 16) |
                                                     (static_cast<std::uint32_t>(lo) & 0xffff)));
}

struct LumaCoefficients {
  __m256i blue_red, green, offset, mask;
};

/// 8 pixels' Y as int32 lanes, in order, from their B,R and G,A halves.
WARPREEL_AVX2 inline __m256i Luma8(__m256i br, __m256i ga, const LumaCoefficients& k) {
  __m256i sum = _mm256_add_epi32(_mm256_madd_epi16(br, k.blue_red), _mm256_madd_epi16(ga, k.green));
  return _mm256_srai_epi32(_mm256_add_epi32(sum, k.offset), kShift);
}

WARPREEL_AVX2 int RowPairAvx2(const std::uint32_t* const rows[4], int width, std::uint8_t* y0,
                              std::uint8_t* y1, const ColumnSums& sums) {
  const LumaCoefficients k{Pair16(kYb, kYr), Pair16(kYg, 0), _mm256_set1_epi32(kLumaOffset),
                           _mm256_set1_epi32(static_cast<std::int32_t>(kLowBytes))};
  const __m256i order = _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7);
  int x = 0;
  for (; x + 32 <= width; x += 32) {
    __m256i luma[2][4];
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {  // 8 pixels at a time
      const int at = x + 8 * q;
      __m256i br[4], ga[4];
#pragma GCC unroll 4
      for (int r = 0; r < 4; ++r) {
        __m256i p = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(rows[r] + at));
        br[r] = _mm256_and_si256(p, k.mask);
        ga[r] = _mm256_and_si256(_mm256_srli_epi32(p, 8), k.mask);
      }
      luma[0][q] = Luma8(br[1], ga[1], k);
      luma[1][q] = Luma8(br[2], ga[2], k);
      __m256i mid_br = _mm256_add_epi32(br[1], br[2]), mid_ga = _mm256_add_epi32(ga[1], ga[2]);
      __m256i sum_br = _mm256_add_epi32(_mm256_add_epi32(br[0], br[3]),
                                        _mm256_add_epi32(mid_br, _mm256_add_epi32(mid_br, mid_br)));
      __m256i sum_ga = _mm256_add_epi32(_mm256_add_epi32(ga[0], ga[3]),
                                        _mm256_add_epi32(mid_ga, _mm256_add_epi32(mid_ga, mid_ga)));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums.br + at), sum_br);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(sums.ga + at), sum_ga);
    }
    std::uint8_t* out[2] = {y0, y1};
#pragma GCC unroll 2
    for (int r = 0; r < 2; ++r) {
      // packs work within 128-bit lanes: bytes come out as q0[0-3] q1[0-3] q2[0-3] q3[0-3] |
      // q0[4-7] ...
      __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(luma[r][0], luma[r][1]),
                                          _mm256_packs_epi32(luma[r][2], luma[r][3]));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out[r] + x),
                          _mm256_permutevar8x32_epi32(bytes, order));
    }
  }
  return x;
}

// The same integers on 16 pixels a register: 64 columns a step

WARPREEL_AVX512 inline __m512i Pair16x16(std::int32_t lo, std::int32_t hi) {
  return _mm512_set1_epi32(static_cast<std::int32_t>((static_cast<std::uint32_t>(hi) << 16) |
                                                     (static_cast<std::uint32_t>(lo) & 0xffff)));
}

// (shifts and the permute are the zero-masked forms with every lane kept: GCC 12 warns of the
// plain forms' undefined pass-through operand)
constexpr __mmask16 kAll = 0xffff;

WARPREEL_AVX512 int RowPairAvx512(const std::uint32_t* const rows[4], int width, std::uint8_t* y0,
                                  std::uint8_t* y1, const ColumnSums& sums) {
  const __m512i blue_red = Pair16x16(kYb, kYr), green = Pair16x16(kYg, 0);
  const __m512i offset = _mm512_set1_epi32(kLumaOffset);
  const __m512i mask = _mm512_set1_epi32(static_cast<std::int32_t>(kLowBytes));
  // packs work within 128-bit lanes: dword k*4+q of the packed bytes holds quarter q's lane k
  const __m512i order = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  const auto luma = [&](__m512i br, __m512i ga) WARPREEL_AVX512 {
    const __m512i sum =
        _mm512_add_epi32(_mm512_madd_epi16(br, blue_red), _mm512_madd_epi16(ga, green));
    return _mm512_maskz_srai_epi32(kAll, _mm512_add_epi32(sum, offset), kShift);
  };
  int x = 0;
  for (; x + 64 <= width; x += 64) {
    __m512i out[2][4];
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {  // 16 pixels at a time
      const int at = x + 16 * q;
      __m512i br[4], ga[4];
#pragma GCC unroll 4
      for (int r = 0; r < 4; ++r) {
        const __m512i p = _mm512_loadu_si512(rows[r] + at);
        br[r] = _mm512_and_si512(p, mask);
        ga[r] = _mm512_and_si512(_mm512_maskz_srli_epi32(kAll, p, 8), mask);
      }
      out[0][q] = luma(br[1], ga[1]);
      out[1][q] = luma(br[2], ga[2]);
      const __m512i mid_br = _mm512_add_epi32(br[1], br[2]),
                    mid_ga = _mm512_add_epi32(ga[1], ga[2]);
      _mm512_storeu_si512(
          sums.br + at,
          _mm512_add_epi32(_mm512_add_epi32(br[0], br[3]),
                           _mm512_add_epi32(mid_br, _mm512_add_epi32(mid_br, mid_br))));
      _mm512_storeu_si512(
          sums.ga + at,
          _mm512_add_epi32(_mm512_add_epi32(ga[0], ga[3]),
                           _mm512_add_epi32(mid_ga, _mm512_add_epi32(mid_ga, mid_ga))));
    }
    std::uint8_t* rows_out[2] = {y0, y1};
#pragma GCC unroll 2
    for (int r = 0; r < 2; ++r) {
      const __m512i bytes = _mm512_packus_epi16(_mm512_packs_epi32(out[r][0], out[r][1]),
                                                _mm512_packs_epi32(out[r][2], out[r][3]));
      _mm512_storeu_si512(rows_out[r] + x, _mm512_maskz_permutexvar_epi32(kAll, order, bytes));
    }
  }
  return x;
}

struct ChromaCoefficients {
  __m256i cb_br, cb_g, cr_br, cr_g, offset;
};

/// v[c + k - 1] + 2 v[c + k] + v[c + k + 1] for k = 0..7
WARPREEL_AVX2 inline __m256i Filtered121(const std::uint32_t* v, int c) {
  __m256i left = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + c - 1));
  __m256i centre = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + c));
  __m256i right = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(v + c + 1));
  return _mm256_add_epi32(_mm256_add_epi32(left, right), _mm256_add_epi32(centre, centre));
}

/// Chroma samples i0..i0+3 as int32 [cb cr cb cr | cb cr cb cr], already shifted down
WARPREEL_AVX2 inline __m256i Chroma4(const ColumnSums& sums, int i0, const ChromaCoefficients& k) {
  // Columns 2i0 .. 2i0+7 (sum index + 1), each filtered 1 2 1 with its neighbours; the even
  // columns are the samples, the odd ones are computed and dropped
  const int c = 2 * i0 + 1;
  __m256i br = Filtered121(sums.br, c), ga = Filtered121(sums.ga, c);
  __m256i cb = _mm256_add_epi32(_mm256_madd_epi16(br, k.cb_br), _mm256_madd_epi16(ga, k.cb_g));
  __m256i cr = _mm256_add_epi32(_mm256_madd_epi16(br, k.cr_br), _mm256_madd_epi16(ga, k.cr_g));
  // Even lanes from cb, and cr's even lanes moved into the odd ones
  __m256i both = _mm256_blend_epi32(cb, _mm256_slli_epi64(cr, 32), 0xaa);
  return _mm256_srai_epi32(_mm256_add_epi32(both, k.offset), kChromaShift);
}

WARPREEL_AVX2 int ChromaRowAvx2(const ColumnSums& sums, int chroma_width, std::uint8_t* cb,
                                std::uint8_t* cr) {
  const ChromaCoefficients k{Pair16(kCbB, kCbR), Pair16(kCbG, 0), Pair16(kCrB, kCrR),
                             Pair16(kCrG, 0), _mm256_set1_epi32(kChromaOffset)};
  // After the packs below, bytes are cb cr pairs of samples 0 1 4 5 2 3 6 7: gather cb, then cr
  const __m128i split = _mm_setr_epi8(0, 2, 8, 10, 4, 6, 12, 14, 1, 3, 9, 11, 5, 7, 13, 15);
  int i = 0;
  // The last group reads up to sum index 2i+17 <= width+1, the repeated edge column
  for (; i + 8 <= chroma_width; i += 8) {
    __m256i a = Chroma4(sums, i, k), b = Chroma4(sums, i + 4, k);
    // words: a0 a1 b0 b1 | a2 a3 b2 b3 (each a cb cr pair); bytes, saturated as Clamp8 does
    __m256i bytes = _mm256_packus_epi16(_mm256_packs_epi32(a, b), _mm256_setzero_si256());
    __m128i pairs = _mm256_castsi256_si128(_mm256_permute4x64_epi64(bytes, 0x08));  // qwords 0, 2
    __m128i planar = _mm_shuffle_epi8(pairs, split);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cb + i), planar);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(cr + i), _mm_srli_si128(planar, 8));
  }
  return i;
}

// GCC 12's intrinsics start from an undefined vector, which -Wmaybe-uninitialized takes for a
// read of an uninitialised value (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
/// ChromaRowAvx2 on 16 samples a step, each filtered from its three columns only (the AVX2 code
/// filters every column and drops the odd ones): the same integers. Returns the samples done.
WARPREEL_AVX512 int ChromaRowAvx512(const ColumnSums& sums, int chroma_width, std::uint8_t* cb,
                                    std::uint8_t* cr) {
  const __m512i cb_br = Pair16x16(kCbB, kCbR), cb_g = Pair16x16(kCbG, 0);
  const __m512i cr_br = Pair16x16(kCrB, kCrR), cr_g = Pair16x16(kCrG, 0);
  const __m512i offset = _mm512_set1_epi32(kChromaOffset), zero = _mm512_setzero_si512();
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  // Sample i takes sum indices 2i, 2i+1 and 2i+2, weighted 1 2 1
  const auto filtered = [&](const std::uint32_t* v) WARPREEL_AVX512 {
    const __m512i a = _mm512_loadu_si512(v), b = _mm512_loadu_si512(v + 16);
    const __m512i left = _mm512_permutex2var_epi32(a, even, b);
    const __m512i centre = _mm512_permutex2var_epi32(a, odd, b);
    // (index 2i+32, the last sample's right column, alone: the sums end at index width+1)
    const __m512i right = _mm512_alignr_epi32(_mm512_maskz_loadu_epi32(1, v + 32), left, 1);
    return _mm512_add_epi32(_mm512_add_epi32(left, right), _mm512_add_epi32(centre, centre));
  };
  const auto store = [&](__m512i v, std::uint8_t* out) WARPREEL_AVX512 {
    // Clamp8, then the low byte of each lane
    const __m512i clamped = _mm512_min_epi32(_mm512_max_epi32(v, zero), _mm512_set1_epi32(255));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm512_cvtepi32_epi8(clamped));
  };
  int i = 0;
  // The last group reads up to sum index 2i+32 <= width, one short of the repeated edge column
  for (; i + 16 <= chroma_width; i += 16) {
    const __m512i br = filtered(sums.br + 2 * i), ga = filtered(sums.ga + 2 * i);
    const __m512i u = _mm512_add_epi32(_mm512_madd_epi16(br, cb_br), _mm512_madd_epi16(ga, cb_g));
    const __m512i v = _mm512_add_epi32(_mm512_madd_epi16(br, cr_br), _mm512_madd_epi16(ga, cr_g));
    store(_mm512_srai_epi32(_mm512_add_epi32(u, offset), kChromaShift), cb + i);
    store(_mm512_srai_epi32(_mm512_add_epi32(v, offset), kChromaShift), cr + i);
  }
  return i;
}
#pragma GCC diagnostic pop

bool CpuHasAvx2() {
  return cpu::HasAvx2();
}
#else
bool CpuHasAvx2() {
  return false;
}
#endif

const std::uint32_t* Row(const std::uint8_t* argb, int stride, int height, int y) {
  return reinterpret_cast<const std::uint32_t*>(
      argb + static_cast<std::ptrdiff_t>(std::clamp(y, 0, height - 1)) * stride);
}

std::uint8_t* PlaneRow(const YuvPlanes& out, int plane, int y) {
  return out.data[plane] + static_cast<std::ptrdiff_t>(y) * out.linesize[plane];
}

}  // namespace

bool YuvHasSimd() {
  return CpuHasAvx2();
}

namespace {

/// Columns [begin, end) of a row pair that may hold something other than the background.
struct Run {
  int begin, end;
};

// A run's luma and column sums are computed this far beyond it: past the one column its chroma
// samples' filter reaches, rounded to the vector step, so a run starts on a 32-pixel boundary.
constexpr int kRunMargin = 32;
static_assert(Damage::kTileWidth % kRunMargin == 0 && Damage::kTileHeight % 2 == 0);

/// The luma columns a run's conversion writes: the run and its margins.
Run LumaSpan(const Run& run, int width) {
  return {std::max(0, run.begin - kRunMargin), std::min(width, run.end + kRunMargin)};
}

/// The chroma samples it writes: sample i filters columns 2i - 1 .. 2i + 1, so the run's columns
/// reach samples begin / 2 .. end / 2, and their filters the columns begin - 1 .. end + 1, in
/// the margin.
Run ChromaSpan(const Run& run, int width) {
  return {run.begin / 2, std::min(width / 2, run.end / 2 + 1)};
}

/// The runs of row pair j (rows 2j and 2j + 1, whose chroma also reads rows 2j - 1 and 2j + 2):
/// the dirty tiles of those rows, merged where their margins would meet. Without damage, the
/// whole row. Worked out once for each span of tile rows: consecutive row pairs mostly read
/// the same ones, and scanning a frame's tiles once per row pair cost a quarter of converting it.
class DirtyRuns {
 public:
  DirtyRuns(const Damage* damage, int width, int height)
      : damage_(damage), width_(width), height_(height) {
    if (!damage) runs_.push_back({0, width});
  }

  const std::vector<Run>& of(int j) {
    if (!damage_) return runs_;
    const int top = std::max(0, 2 * j - 1) / Damage::kTileHeight;
    const int bottom = std::min(height_ - 1, 2 * j + 2) / Damage::kTileHeight;
    if (top == top_ && bottom == bottom_) return runs_;
    top_ = top, bottom_ = bottom;
    runs_.clear();
    damage_->ForEachRun(top, bottom, [&](int c0, int c1) {
      const Run run{c0 * Damage::kTileWidth, std::min(width_, c1 * Damage::kTileWidth)};
      if (!runs_.empty() && run.begin - runs_.back().end <= 2 * kRunMargin)
        runs_.back().end = run.end;
      else
        runs_.push_back(run);
    });
    return runs_;
  }

 private:
  const Damage* damage_;
  int width_, height_;
  int top_ = -1, bottom_ = -1;
  std::vector<Run> runs_;
};

}  // namespace

void ArgbToYuv420(const std::uint8_t* argb, int stride, int width, int height, const YuvPlanes& out,
                  std::vector<std::uint32_t>& scratch, YuvPath path, const Damage* damage,
                  const Damage* previous) {
  if (damage && !(damage->known && damage->width == width && damage->height == height))
    damage = nullptr;  // no claim about these pixels: convert them all
  // The background's codes are where out already holds them, unless the last frame's background
  // differed
  if (previous && !(damage && previous->known && previous->width == width &&
                    previous->height == height && previous->background == damage->background))
    previous = nullptr;
  // Column sums for columns -1 .. width
  scratch.resize(static_cast<std::size_t>(2) * (width + 2));
  const ColumnSums sums{scratch.data(), scratch.data() + width + 2};
  const ColumnSums interior{sums.br + 1, sums.ga + 1};
  const bool simd = path != YuvPath::Portable && CpuHasAvx2();
#ifdef WARPREEL_YUV_AVX2
  const bool avx512 = simd && path == YuvPath::Fastest && cpu::HasAvx512();
#endif
  // What the conversion of a clean tile's pixels gives: a sample whose filter reads only
  // background pixels sums 32 of them (weights 1 3 3 1 down, 1 2 1 across)
  const std::uint32_t background = damage ? damage->background : 0;
  const std::uint8_t luma_bg = Luma(background);
  std::uint8_t cb_bg, cr_bg;
  Chroma(32 * BlueRed(background), 32 * GreenAlpha(background), cb_bg, cr_bg);
  DirtyRuns dirty(damage, width, height), dirty_before(previous, width, height);
  // One pass down the picture, two rows at a time, while the four rows chroma reads are in cache
  for (int j = 0; j < height / 2; ++j) {
    const std::uint32_t* rows[4];
    for (int k = 0; k < 4; ++k) rows[k] = Row(argb, stride, height, 2 * j - 1 + k);
    std::uint8_t* y0 = PlaneRow(out, 0, 2 * j);
    std::uint8_t* y1 = PlaneRow(out, 0, 2 * j + 1);
    std::uint8_t* cb = PlaneRow(out, 1, j);
    std::uint8_t* cr = PlaneRow(out, 2, j);
    const std::vector<Run>& runs = dirty.of(j);
    const std::vector<Run>& before = dirty_before.of(j);
    // Background codes for luma columns [a, b) or chroma samples, only where the previous frame's
    // runs wrote (elsewhere they are there already)
    const auto fill = [&](std::uint8_t* row, int a, int b, std::uint8_t code, bool luma) {
      if (!previous) {
        std::memset(row + a, code, std::max(0, b - a));
        return;
      }
      for (const Run& run : before) {
        const Run span = luma ? LumaSpan(run, width) : ChromaSpan(run, width);
        const int lo = std::max(a, span.begin), hi = std::min(b, span.end);
        if (lo < hi) std::memset(row + lo, code, hi - lo);
      }
    };
    int luma_done = 0, chroma_done = 0;  // columns and samples written so far
    for (const Run& run : runs) {
      const auto [from, to] = LumaSpan(run, width);
      fill(y0, luma_done, from, luma_bg, true);
      fill(y1, luma_done, from, luma_bg, true);
      int done = from;
#ifdef WARPREEL_YUV_AVX2
      if (simd) {
        const std::uint32_t* shifted[4] = {rows[0] + from, rows[1] + from, rows[2] + from,
                                           rows[3] + from};
        if (avx512) {  // 64 columns a step, then the AVX2 code's 32 for what is left
          const int wide = RowPairAvx512(shifted, to - from, y0 + from, y1 + from,
                                         {interior.br + from, interior.ga + from});
          done += wide;
          for (const std::uint32_t*& row : shifted) row += wide;
        }
        done += RowPairAvx2(shifted, to - done, y0 + done, y1 + done,
                            {interior.br + done, interior.ga + done});
      }
#endif
      RowPair(rows, done, to, y0, y1, interior);
      luma_done = to;
      // Column -1 and column width repeat the edge columns
      if (from == 0) sums.br[0] = sums.br[1], sums.ga[0] = sums.ga[1];
      if (to == width) sums.br[width + 1] = sums.br[width], sums.ga[width + 1] = sums.ga[width];
      const auto [first, last] = ChromaSpan(run, width);
      fill(cb, chroma_done, first, cb_bg, false);
      fill(cr, chroma_done, first, cr_bg, false);
      int chroma = first;
#ifdef WARPREEL_YUV_AVX2
      if (simd) {
        const ColumnSums from{sums.br + 2 * first, sums.ga + 2 * first};
        if (avx512) chroma += ChromaRowAvx512(from, last - first, cb + first, cr + first);
        const int done = chroma - first;
        chroma += ChromaRowAvx2({from.br + 2 * done, from.ga + 2 * done}, last - chroma,
                                cb + chroma, cr + chroma);
      }
#endif
      ChromaRow(sums, chroma, last, cb, cr);
      chroma_done = last;
    }
    fill(y0, luma_done, width, luma_bg, true);
    fill(y1, luma_done, width, luma_bg, true);
    fill(cb, chroma_done, width / 2, cb_bg, false);
    fill(cr, chroma_done, width / 2, cr_bg, false);
  }
}

void ArgbToYuv444(const std::uint8_t* argb, int stride, int width, int height,
                  const YuvPlanes& out) {
  for (int y = 0; y < height; ++y) {
    const std::uint32_t* src = Row(argb, stride, height, y);
    std::uint8_t* luma = PlaneRow(out, 0, y);
    std::uint8_t* cb = PlaneRow(out, 1, y);
    std::uint8_t* cr = PlaneRow(out, 2, y);
    for (int x = 0; x < width; ++x) {
      std::uint32_t p = src[x];
      std::int32_t r = Red(p), g = Green(p), b = Blue(p);
      luma[x] = Luma(p);
      cb[x] = Clamp8((kCbB * b + kCbG * g + kCbR * r + kChroma444Offset) >> kShift);
      cr[x] = Clamp8((kCrB * b + kCrG * g + kCrR * r + kChroma444Offset) >> kShift);
    }
  }
}

}  // namespace warpreel
