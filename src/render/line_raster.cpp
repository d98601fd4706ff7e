#include "render/line_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "pixels/cpu.h"
#include "render/blend_avx512.h"
#include "render/raster_color.h"
#include "render/stroke_masks.h"

namespace warpreel {
namespace {

/// The length of [d - 1/2, d + 1/2] (a pixel's box across the band, its centre d from the
/// band's middle) inside [-h, h] (the band of half-width h).
inline float Overlap(float d, float h) {
  return std::max(0.0f, std::min(d + 0.5f, h) - std::max(d - 0.5f, -h));
}

/// A coverage in [0, 1] as a mask byte.
inline std::uint8_t CoverageByte(float coverage) {
  return static_cast<std::uint8_t>(static_cast<int>(coverage * 255.0f + 0.5f));
}

/// What the coverage of a row's pixels takes of its piece (see LineRaster::cover).
struct RowOfPiece {
  float ax, tx, nx;    ///< the piece's start's x, its direction's and its normal's x
  float s_row, d_row;  ///< the row's centre's share of along and across
  float length;        ///< of the piece
  float round_start, round_end, start_off, end_off;  ///< its ends, rounded or cut
  float hw;                                          ///< half the line's width
};

/// Coverage of one pixel of the row, centre x + 1/2: its box's overlap with the band across
/// the piece, times its share along it (cut ends), with the distance past a rounded end.
inline float CoverageAt(const RowOfPiece& r, int x) {
  const float vx = x + 0.5f - r.ax;
  const float s = vx * r.tx + r.s_row, across = vx * r.nx + r.d_row;
  const float past = std::min(s, 0.0f) * r.round_start + std::max(s - r.length, 0.0f) * r.round_end;
  const float d = std::sqrt(across * across + past * past);
  const float along =
      std::max(0.0f, std::min(1.0f, std::min(s + r.start_off, r.length - s + r.end_off)));
  return Overlap(d, r.hw) * along;
}

/// Raises row[col0..col1] to the pixels' coverage of the piece, one pixel at a time.
void CoverRow(const RowOfPiece& r, std::uint8_t* row, int col0, int col1) {
  for (int x = col0; x <= col1; ++x) {
    row[x] = std::max(row[x], CoverageByte(CoverageAt(r, x)));
  }
}

#if defined(__x86_64__)
// GCC 12's float intrinsics start from _mm512_undefined_ps(), which -Wmaybe-uninitialized and
// -Wuninitialized take for a read of an uninitialised value (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
/// A piece's terms (RowOfPiece but the row's) in every lane.
struct PieceLanes {
  __m512 ax, tx, nx, length, hw, minus_hw, round_start, round_end, start_off, end_off;
};
WARPREEL_AVX512 inline PieceLanes LanesOf(const RowOfPiece& r) {
  return {_mm512_set1_ps(r.ax),          _mm512_set1_ps(r.tx),        _mm512_set1_ps(r.nx),
          _mm512_set1_ps(r.length),      _mm512_set1_ps(r.hw),        _mm512_set1_ps(-r.hw),
          _mm512_set1_ps(r.round_start), _mm512_set1_ps(r.round_end), _mm512_set1_ps(r.start_off),
          _mm512_set1_ps(r.end_off)};
}

/// CoverageByte(CoverageAt(...)) in each lane, for the pixel centres' x less the piece's start
/// vx and the rows' terms s_row and d_row: CoverageAt's float operations in its order (no fused
/// multiply-adds: the file is compiled with -ffp-contract=off), so the same bytes.
/// std::min(a, b) is b < a ? b : a and std::max(a, b) is a < b ? b : a; min_ps(a, b) and
/// max_ps(a, b) return b unless a is strictly less (greater), which differs only in the sign of
/// a zero, and no zero's sign reaches a byte here.
WARPREEL_AVX512 inline __m128i CoverageLanes(const PieceLanes& p, __m512 vx, __m512 s_row,
                                             __m512 d_row) {
  const __m512 half = _mm512_set1_ps(0.5f), zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1);
  const __m512 s = _mm512_add_ps(_mm512_mul_ps(vx, p.tx), s_row);
  const __m512 across = _mm512_add_ps(_mm512_mul_ps(vx, p.nx), d_row);
  const __m512 past =
      _mm512_add_ps(_mm512_mul_ps(_mm512_min_ps(s, zero), p.round_start),
                    _mm512_mul_ps(_mm512_max_ps(_mm512_sub_ps(s, p.length), zero), p.round_end));
  const __m512 d =
      _mm512_sqrt_ps(_mm512_add_ps(_mm512_mul_ps(across, across), _mm512_mul_ps(past, past)));
  const __m512 along = _mm512_max_ps(
      zero,
      _mm512_min_ps(one, _mm512_min_ps(_mm512_add_ps(s, p.start_off),
                                       _mm512_add_ps(_mm512_sub_ps(p.length, s), p.end_off))));
  const __m512 overlap =
      _mm512_max_ps(zero, _mm512_sub_ps(_mm512_min_ps(_mm512_add_ps(d, half), p.hw),
                                        _mm512_max_ps(_mm512_sub_ps(d, half), p.minus_hw)));
  const __m512 coverage = _mm512_mul_ps(overlap, along);
  return _mm512_cvtepi32_epi8(
      _mm512_cvttps_epi32(_mm512_add_ps(_mm512_mul_ps(coverage, _mm512_set1_ps(255.0f)), half)));
}

/// CoverRow on 16 pixels at a time. The coverage is read with a plain load wherever 16 bytes
/// lie before end (a masked load waits on the previous piece's masked stores to the same bytes:
/// 2-3% of ggx's draw); only the row's columns are written.
WARPREEL_AVX512 void CoverRowAvx512(const RowOfPiece& r, std::uint8_t* row, int col0, int col1,
                                    const std::uint8_t* end) {
  const PieceLanes p = LanesOf(r);
  const __m512 s_row = _mm512_set1_ps(r.s_row), d_row = _mm512_set1_ps(r.d_row);
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (int x = col0; x <= col1; x += 16) {
    const int count = std::min(16, col1 + 1 - x);
    const __mmask16 live = static_cast<__mmask16>((1u << count) - 1);
    const __m512 xf = _mm512_cvtepi32_ps(_mm512_add_epi32(_mm512_set1_epi32(x), lanes));
    const __m512 vx = _mm512_sub_ps(_mm512_add_ps(xf, _mm512_set1_ps(0.5f)), p.ax);
    const __m128i bytes = CoverageLanes(p, vx, s_row, d_row);
    const __m128i old = end - (row + x) >= 16
                            ? _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + x))
                            : _mm_maskz_loadu_epi8(live, row + x);
    _mm_mask_storeu_epi8(row + x, live, _mm_max_epu8(old, bytes));
  }
}

/// A short piece's coverage over its box of rows [row0, row1] and columns [col0, col1]
/// (col1 - col0 < 8), two rows a step, eight columns each: the row's terms (yc, vy, s_row,
/// d_row) worked out in each lane as cover() works them out, so the same bytes as CoverRowAvx512
/// row by row. A short piece's box is a few pixels wide, and a row a step left most of the 16
/// lanes idle (triangle's outlines are 97-point polylines: 4,000 pieces of ~3 px a frame).
WARPREEL_AVX512 void CoverBoxAvx512(const RowOfPiece& r, float ay, float ty, float ny,
                                    std::uint8_t* mask, int width, int row0, int row1, int col0,
                                    int col1, const std::uint8_t* end) {
  const PieceLanes p = LanesOf(r);
  const __m512 half = _mm512_set1_ps(0.5f);
  const __m512 vay = _mm512_set1_ps(ay), vty = _mm512_set1_ps(ty), vny = _mm512_set1_ps(ny);
  // Lanes 0-7: the first row's columns, 8-15: the next row's
  const __m512i columns = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __m512i second = _mm512_setr_epi32(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1);
  const __m512 xf = _mm512_cvtepi32_ps(_mm512_add_epi32(_mm512_set1_epi32(col0), columns));
  const __m512 vx = _mm512_sub_ps(_mm512_add_ps(xf, half), p.ax);
  const __mmask16 in_row = static_cast<__mmask16>((1u << (col1 + 1 - col0)) - 1);
  for (int y = row0; y <= row1; y += 2) {
    const __m512 yc =
        _mm512_add_ps(_mm512_cvtepi32_ps(_mm512_add_epi32(_mm512_set1_epi32(y), second)), half);
    const __m512 vy = _mm512_sub_ps(yc, vay);
    const __m128i bytes = CoverageLanes(p, vx, _mm512_mul_ps(vy, vty), _mm512_mul_ps(vy, vny));
    for (int k = 0; k < 2 && y + k <= row1; ++k) {
      std::uint8_t* at = mask + std::size_t(y + k) * width + col0;
      const __m128i mine = k ? _mm_srli_si128(bytes, 8) : bytes;
      const __m128i old = end - at >= 8 ? _mm_loadl_epi64(reinterpret_cast<const __m128i*>(at))
                                        : _mm_maskz_loadu_epi8(in_row, at);
      _mm_mask_storeu_epi8(at, in_row, _mm_max_epu8(old, mine));
    }
  }
}
#pragma GCC diagnostic pop
#endif

/// The left (1-8) coverage bytes at cover as a word (the rest zero), and those bytes cleared
/// (unless all zero and skip_zero); a whole group's by one load and one store, not a call.
[[gnu::always_inline]] inline std::uint64_t TakeCoverage(std::uint8_t* cover, int left,
                                                         bool skip_zero) {
  std::uint64_t word = 0;
  if (left == 8)
    std::memcpy(&word, cover, 8);
  else
    for (int k = 0; k < left; ++k) word |= std::uint64_t(cover[k]) << (8 * k);
  if (skip_zero && !word) return 0;
  if (left == 8) {
    const std::uint64_t zero = 0;
    std::memcpy(cover, &zero, 8);
  } else {
    for (int k = 0; k < left; ++k) cover[k] = 0;
  }
  return word;
}

#if defined(__x86_64__)
/// The group of left (1-8) pixels at p blended with the coverage bytes of word (the first left,
/// the rest zero) as BlendCoverage blends them. The pixels are read with a plain load wherever
/// 32 bytes lie before end; only the group's are written.
template <bool kOpaque>
WARPREEL_AVX512 inline void BlendGroup(std::uint8_t* p, std::uint64_t word, int left,
                                       const avx512::Color& color, const std::uint8_t* end) {
  // (each coverage byte spread over its pixel's four words, as Spread8)
  const __m256i order = _mm256_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3,  //
                                         4, 4, 4, 4, 5, 5, 5, 5, 6, 6, 6, 6, 7, 7, 7, 7);
  const __m512i spread = _mm512_cvtepu8_epi16(
      _mm256_shuffle_epi8(_mm256_set1_epi64x(static_cast<long long>(word)), order));
  const __mmask32 bytes =
      left == 8 ? ~__mmask32(0) : static_cast<__mmask32>((std::uint64_t(1) << (4 * left)) - 1);
  const __m512i under = end - p >= 32 ? avx512::Widen32(p) : avx512::Widen(p, bytes);
  avx512::Store(p, bytes, avx512::Over<kOpaque>(under, spread, color));
}
#endif

#if defined(__x86_64__)
/// A tile's blend: its rows' coverage (a row of the frame's mask apart) over its pixels, eight
/// pixels at a time wherever their eight coverage bytes are not all zero, as BlendCoverage blends
/// them (coverage 0 leaves a pixel exactly as it was, so a group's bare pixels may be blended
/// too), clearing the coverage after. A thin line inks a few pixels of each of a tile's rows:
/// one test per group of eight instead of a scan for the row's first and last ink and a run's
/// blend. The pixels are read with a plain load wherever 32 bytes lie before end.
template <bool kOpaque>
WARPREEL_AVX512 void BlendTileAvx512(std::uint8_t* cover, std::size_t cover_stride,
                                     std::uint8_t* pixels, std::size_t stride, int columns,
                                     int rows, std::uint32_t argb, const std::uint8_t* end) {
  namespace v = avx512;
  const v::Color color = v::ColorOf(argb);
  for (int r = 0; r < rows; ++r, cover += cover_stride, pixels += stride) {
    for (int g = 0; g < columns; g += 8) {
      // (fewer than eight only in a tile cut by the frame's right edge: the bytes past it are the
      // next row's)
      const int left = std::min(8, columns - g);
      const std::uint64_t word = TakeCoverage(cover + g, left, /*skip_zero=*/true);
      if (!word) continue;
      BlendGroup<kOpaque>(pixels + 4 * g, word, left, color, end);
    }
  }
}
#endif

/// The end of the run of all-zero bits from acc[from], eight cells at a time, up to to (the cells
/// from there on, fewer than eight, are left to the caller).
int ZeroRun(const float* acc, int from, int to) {
  int next = from;
  while (next + 8 <= to) {
    std::uint64_t pairs[4];
    std::memcpy(pairs, acc + next, sizeof pairs);
    if (pairs[0] | pairs[1] | pairs[2] | pairs[3]) break;
    next += 8;
  }
  return next;
}

/// A filled shape's rows, from their cells' accumulated areas to the frame's pixels.
struct FillRowsJob {
  const float* area;  ///< rows row0..row1 of `columns` cells; column c is the frame's shift + c
  int columns, row0, row1, shift;
  int c_lo, c_hi;        ///< the columns inside the frame
  std::uint8_t* mask;    ///< the frame's coverage rows, zero; a row's edge cells are staged there
  int mask_width;        ///< the frame's width
  std::uint8_t* pixels;  ///< the frame's
  std::size_t stride;
  Damage* damage;  ///< null if not known
};

/// Each row's running sum is each pixel's coverage: only cells near an edge hold an area,
/// between them the sum holds, and a run of one byte (a shape's inside) is blended as one
/// constant (ops.run); the cells near edges are staged in the frame's coverage row and blended
/// from there (ops.edges, which clears them). Each pixel is blended once, with its coverage, as
/// the tile-by-tile blend of the strokes would. ops.next(acc, c, to): the first cell from c with
/// a nonzero area (by its bits or as a float: a -0 ending a run early only makes a cell of the
/// run's own coverage an edge cell), or to.
template <class Ops>
[[gnu::always_inline]] inline void FillRows(const FillRowsJob& job, Ops& ops) {
  const int shift = job.shift, columns = job.columns, c_lo = job.c_lo, c_hi = job.c_hi;
  // (a winding of 2 or more counts once: the nonzero rule)
  const auto area_byte = [](float sum) { return CoverageByte(std::min(1.0f, std::abs(sum))); };
  // The tiles inked, a row of tiles at a time: the columns its rows inked
  int band = -1, band_lo = 0, band_hi = -1;
  const auto mark_band = [&] {
    if (job.damage && band_hi >= band_lo)
      job.damage->mark(band_lo, band * Damage::kTileHeight, band_hi + 1,
                       (band + 1) * Damage::kTileHeight);
  };
  for (int y = job.row0; y < job.row1; ++y) {
    const float* acc = job.area + std::size_t(y - job.row0) * columns;
    // column c is cover[shift + c] and the pixel at pixels + 4 * (shift + c)
    std::uint8_t* cover = job.mask + std::size_t(y) * job.mask_width;
    std::uint8_t* pixels = job.pixels + std::size_t(y) * job.stride;
    float sum = 0;
    for (int c = 0; c < c_lo; ++c) sum += acc[c];
    int first = columns, last = -1;
    int edge = -1;  // the first of the edge cells not blended yet
    const auto blend_edges = [&](int to) {
      if (edge < 0) return;
      ops.edges(pixels + 4 * (shift + edge), cover + shift + edge, to - edge);
      edge = -1;
    };
    for (int c = c_lo; c < c_hi;) {
      const int next = ops.next(acc, c, c_hi);
      if (next > c) {
        blend_edges(c);
        if (const std::uint8_t byte = area_byte(sum)) {
          ops.run(pixels + 4 * (shift + c), next - c, byte);
          first = std::min(first, c), last = next - 1;
        }
        c = next;
        continue;
      }
      sum += acc[c];
      if (const std::uint8_t byte = area_byte(sum)) {
        if (edge < 0) edge = c;
        cover[shift + c] = byte;
        first = std::min(first, c), last = c;
      }
      ++c;
    }
    blend_edges(c_hi);
    if (last < 0) continue;
    if (const int tile_row = y / Damage::kTileHeight; tile_row != band) {
      mark_band();
      band = tile_row, band_lo = shift + first, band_hi = shift + last;
    } else {
      band_lo = std::min(band_lo, shift + first), band_hi = std::max(band_hi, shift + last);
    }
  }
  mark_band();
}

/// FillRows' steps through BlendCoverage and BlendConstant.
struct PortableFillOps {
  std::uint32_t argb;
  const std::uint8_t* end;
  int next(const float* acc, int c, int to) const {
    int next = ZeroRun(acc, c, to);
    while (next < to && acc[next] == 0) ++next;
    return next;
  }
  void edges(std::uint8_t* d, std::uint8_t* cover, int n) const {
    BlendCoverage(d, cover, n, argb, end, /*portable=*/true);
    std::fill(cover, cover + n, 0);
  }
  void run(std::uint8_t* d, int n, std::uint8_t byte) const { BlendConstant(d, n, byte, argb); }
};

#if defined(__x86_64__)
/// FillRows' steps in AVX-512, inlined into one function with the colour's vectors: the cells'
/// areas sixteen at a time by their bits; edge cells eight pixels a step as BlendCoverage blends
/// them; a run as BlendConstant blends it (its terms kept from the last run of the same byte).
template <bool kOpaque>
struct Avx512FillOps {
  avx512::Color color;
  std::uint32_t argb;
  const std::uint8_t* end;
  int last_byte = -1;
  __m512i keep, add_even, add_odd;

  WARPREEL_AVX512 int next(const float* acc, int c, int to) const {
    for (; c < to; c += 16) {
      const __mmask16 live =
          to - c >= 16 ? __mmask16(0xffff) : static_cast<__mmask16>((1u << (to - c)) - 1);
      const __m512i v = _mm512_maskz_loadu_epi32(live, acc + c);
      if (const __mmask16 set = _mm512_test_epi32_mask(v, v)) return c + __builtin_ctz(set);
    }
    return to;
  }
  WARPREEL_AVX512 void edges(std::uint8_t* d, std::uint8_t* cover, int n) const {
    for (int g = 0; g < n; g += 8) {
      const int left = std::min(8, n - g);
      BlendGroup<kOpaque>(d + 4 * g, TakeCoverage(cover + g, left, /*skip_zero=*/false), left,
                          color, end);
    }
  }
  WARPREEL_AVX512 void run(std::uint8_t* d, int n, std::uint8_t byte) {
    if (byte != last_byte) {  // BlendConstant's terms for this coverage
      last_byte = byte;
      const OverTerms t = TermsOf(byte, argb);
      keep = _mm512_set1_epi16(static_cast<short>(t.keep));
      add_even = _mm512_set1_epi32(static_cast<int>(t.share[0] | std::uint32_t(t.share[2]) << 16));
      add_odd = _mm512_set1_epi32(static_cast<int>(t.share[1] | std::uint32_t(t.share[3]) << 16));
    }
    const __m512i low = _mm512_set1_epi16(0x00ff);
    for (int x = 0; x < n; x += 16) {
      const int left = std::min(16, n - x);
      const __mmask64 bytes = left == 16 ? ~__mmask64(0) : (__mmask64(1) << (4 * left)) - 1;
      std::uint8_t* p = d + 4 * x;
      const __m512i under =
          end - p >= 64 ? _mm512_loadu_si512(p) : _mm512_maskz_loadu_epi8(bytes, p);
      const __m512i e = _mm512_add_epi16(
          avx512::Div255(_mm512_mullo_epi16(_mm512_and_si512(under, low), keep)), add_even);
      const __m512i o = _mm512_add_epi16(
          avx512::Div255(_mm512_mullo_epi16(_mm512_srli_epi16(under, 8), keep)), add_odd);
      _mm512_mask_storeu_epi8(p, bytes, _mm512_or_si512(e, _mm512_slli_epi16(o, 8)));
    }
  }
};

// (flattened: FillRows and the steps in one function, the colour's vectors in registers)
template <bool kOpaque>
[[gnu::flatten]] WARPREEL_AVX512 void FillRowsAvx512(const FillRowsJob& job, std::uint32_t argb,
                                                     const std::uint8_t* end) {
  Avx512FillOps<kOpaque> ops{avx512::ColorOf(argb), argb, end, -1, {}, {}, {}};
  FillRows(job, ops);
}
#endif

}  // namespace

void LineRaster::cover(const Piece& piece, float hw, bool portable, const Image& image) {
  const int width = width_, height = height_;
  const Vec2f a = piece.a, dir = piece.b - piece.a;
  const float length = std::sqrt(dir.x * dir.x + dir.y * dir.y);
  if (!(length > 1e-6f)) return;  // a point: its neighbours' rounded ends cover the joint
  const Vec2f t = dir / length, n(-t.y, t.x);
  // Pixel centres this far from the segment or farther get no ink (the band and its box filter)
  const float reach = hw + 0.5f;
  // A butt end cuts the band square through its end point (a pixel's box partly past it is
  // partly covered); an end that joins the next piece is rounded, the distance measured to the
  // end point. Written without branches, so that the row's loop compiles to vector code.
  const float round_start = piece.cap_start ? 0.0f : 1.0f, round_end = piece.cap_end ? 0.0f : 1.0f;
  const float start_off = piece.cap_start ? 0.5f : 1e9f, end_off = piece.cap_end ? 0.5f : 1e9f;
  const float y_lo = std::min(piece.a.y, piece.b.y) - reach,
              y_hi = std::max(piece.a.y, piece.b.y) + reach;
  const int row0 = std::max(0, static_cast<int>(std::floor(y_lo)));
  const int row1 = std::min(height - 1, static_cast<int>(std::ceil(y_hi)));
  // A short piece (a grid line's, a dash) is covered over its whole box: working out each row's
  // columns would cost more than the pixels it saves
  const bool short_piece = length < 8;
  const int box0 =
      std::max(0, static_cast<int>(std::floor(std::min(piece.a.x, piece.b.x) - reach)));
  const int box1 =
      std::min(width - 1, static_cast<int>(std::ceil(std::max(piece.a.x, piece.b.x) + reach)));
  // So is a steep piece with rounded ends (one inside a polyline) whose box is at most 16
  // columns wide, one vector: a pixel off a row's columns is more than reach + 0.5 from the
  // piece's part in the row's band and at least reach from the rest, so it gets no ink from it
  // (coverage 0 here, where a byte needs one of 0.002), and the bytes are the row search's, which
  // the portable path keeps (the test comparing them holds)
  const bool whole_box =
      short_piece || (!portable && !piece.cap_start && !piece.cap_end && box1 - box0 < 16);
#if defined(__x86_64__)
  if (whole_box && box1 - box0 < 8 && box0 <= box1 && row0 <= row1 && !portable &&
      cpu::HasAvx512()) {
    const RowOfPiece r{a.x, t.x, n.x, 0, 0, length, round_start, round_end, start_off, end_off, hw};
    CoverBoxAvx512(r, a.y, t.y, n.y, mask_.data(), width, row0, row1, box0, box1,
                   mask_.data() + mask_.size());
    for (int y = row0; y <= row1; ++y) touch(y, box0, box1);
    return;
  }
#endif
  constexpr int kAheadRows = 8;
  for (int y = row0; y <= row1; ++y) {
    const float yc = y + 0.5f;
    // The columns of this row near the segment: its part within reach of the row, widened
    float x_lo, x_hi;
    if (whole_box) {
      x_lo = x_hi = 0;
    } else if (std::abs(dir.y) < 1e-6f) {
      x_lo = std::min(piece.a.x, piece.b.x), x_hi = std::max(piece.a.x, piece.b.x);
    } else {
      const float u0 = std::clamp((yc - reach - a.y) / dir.y, 0.0f, 1.0f);
      const float u1 = std::clamp((yc + reach - a.y) / dir.y, 0.0f, 1.0f);
      const float xa = a.x + u0 * dir.x, xb = a.x + u1 * dir.x;
      x_lo = std::min(xa, xb), x_hi = std::max(xa, xb);
    }
    const int col0 = whole_box ? box0 : std::max(0, static_cast<int>(std::floor(x_lo - reach)));
    const int col1 =
        whole_box ? box1 : std::min(width - 1, static_cast<int>(std::ceil(x_hi + reach)));
    if (col0 > col1) continue;
    std::uint8_t* row = mask_.data() + std::size_t(y) * width;
    // The coverage rows a frame's width apart were each a wait on memory (no prefetcher follows
    // them across pages), and so were the pixels in blend(): both of the row kAheadRows on are
    // fetched now, at this row's columns (a piece moves less than a cache line in that many
    // rows, or its rows are long), and blend() finds the pixels in cache
    if (y + kAheadRows <= row1) {
      __builtin_prefetch(row + std::size_t(kAheadRows) * width + col0, 1);
      __builtin_prefetch(row + std::size_t(kAheadRows) * width + col1, 1);
      const std::uint8_t* pixels = image.pixels.data() + std::size_t(y + kAheadRows) * image.stride;
      __builtin_prefetch(pixels + 4 * col0, 1);
      __builtin_prefetch(pixels + 4 * col1, 1);
    }
    const float vy = yc - a.y;
    const RowOfPiece r{a.x,         t.x,       n.x,       vy * t.y, vy * n.y, length,
                       round_start, round_end, start_off, end_off,  hw};
#if defined(__x86_64__)
    if (!portable && cpu::HasAvx512())
      CoverRowAvx512(r, row, col0, col1, mask_.data() + mask_.size());
    else
#endif
      CoverRow(r, row, col0, col1);
    // The tiles the row's columns lie in (a few may stay bare: blend skips those)
    touch(y, col0, col1);
  }
}

void LineRaster::touch(int y, int col0, int col1) {
  const int tile_row = (y / Damage::kTileHeight) * columns_;
  for (int c = col0 / Damage::kTileWidth; c <= col1 / Damage::kTileWidth; ++c)
    if (!tiles_[tile_row + c]) tiles_[tile_row + c] = 1, touched_.push_back(tile_row + c);
}

void LineRaster::blend(std::uint32_t argb, Image& image, bool portable) {
  // A line's tiles lie along it, each on rows of its own, a frame's row (7.7 kB at 1080p) apart:
  // no prefetcher guesses the next one, so each row was a wait on memory. The rows of the tile
  // kAhead tiles on are fetched while this one is blended.
  constexpr std::size_t kAhead = 6;
  const auto box = [&](int tile) {
    const int x0 = (tile % columns_) * Damage::kTileWidth,
              y0 = (tile / columns_) * Damage::kTileHeight;
    return PixelBox{x0, y0, std::min(width_, x0 + Damage::kTileWidth),
                    std::min(height_, y0 + Damage::kTileHeight)};
  };
  const auto fetch = [&](int tile) {
    const PixelBox b = box(tile);
    FetchRows(image, b.x0, b.x1, b.y0, b.y1);
  };
  for (std::size_t k = 0; k < std::min(kAhead, touched_.size()); ++k) fetch(touched_[k]);
#if defined(__x86_64__)
  const bool fast = !portable && cpu::HasAvx512();
  const std::uint8_t* end = image.pixels.data() + image.pixels.size();
#else
  (void)portable;
#endif
  for (std::size_t k = 0; k < touched_.size(); ++k) {
    const int tile = touched_[k];
    if (k + kAhead < touched_.size()) fetch(touched_[k + kAhead]);
    tiles_[tile] = 0;
    const auto [x0, y0, x1, y1] = box(tile);
#if defined(__x86_64__)
    if (fast) {
      (argb >> 24 == 255
           ? BlendTileAvx512<true>
           : BlendTileAvx512<false>)(mask_.data() + std::size_t(y0) * width_ + x0, width_,
                                     image.pixels.data() + std::size_t(y0) * image.stride + 4 * x0,
                                     image.stride, x1 - x0, y1 - y0, argb, end);
      if (image.damage.known) image.damage.mark(x0, y0, x1, y1);
      continue;
    }
#endif
    for (int y = y0; y < y1; ++y) {
      std::uint8_t* cover = mask_.data() + std::size_t(y) * width_ + x0;
      // Only the row's columns with ink are blended (pixels of coverage 0 between them stay as
      // they are), found eight coverage bytes at a time; a bare row is skipped
      int first = x1 - x0, last = -1;
      for (int x = 0; x < x1 - x0; x += 8) {
        std::uint64_t word = 0;
        std::memcpy(&word, cover + x, std::min(8, x1 - x0 - x));
        if (!word) continue;
        // (little-endian: the lowest set byte is the leftmost pixel)
        first = std::min(first, x + __builtin_ctzll(word) / 8);
        last = x + 7 - __builtin_clzll(word) / 8;
      }
      if (last < 0) continue;
      BlendCoverage(image.pixels.data() + std::size_t(y) * image.stride + 4 * (x0 + first),
                    cover + first, last + 1 - first, argb,
                    image.pixels.data() + image.pixels.size());
      std::fill(cover + first, cover + last + 1, 0);
    }
    if (image.damage.known) image.damage.mark(x0, y0, x1, y1);
  }
  touched_.clear();
}

void LineRaster::resize(const Image& image) {
  if (image.width == width_ && image.height == height_) return;
  width_ = image.width, height_ = image.height;
  columns_ = (width_ + Damage::kTileWidth - 1) / Damage::kTileWidth;
  const int rows = (height_ + Damage::kTileHeight - 1) / Damage::kTileHeight;
  mask_.assign(std::size_t(width_) * height_, 0);
  tiles_.assign(std::size_t(columns_) * rows, 0);
}

bool LineRaster::fill(const Polyline& line, Image& image, bool portable) {
  if (!HasFill(line)) return true;
  const std::uint32_t argb = PremultipliedArgb(line.fill);
  if (argb >> 24 == 0) return true;
  const auto [lo, hi] = BoundsOf(line);
  if (hi.x - lo.x > kMaxFillWidth) return false;
  resize(image);
  // The shape's rows inside the frame, and its columns whole (a column left of the frame still
  // counts: the areas accumulate from the shape's left edge)
  // (clamped as floats: a shape far off the frame has coordinates no int holds)
  const int row0 = static_cast<int>(std::clamp(std::floor(lo.y), 0.0f, float(height_)));
  const int row1 = static_cast<int>(std::clamp(std::ceil(hi.y), 0.0f, float(height_)));
  if (row0 >= row1 || hi.x < 0 || lo.x >= width_) return true;
  const float left = std::floor(lo.x);
  const int columns = static_cast<int>(std::ceil(hi.x) - left) + 2;
  area_.assign(std::size_t(columns) * (row1 - row0), 0.0f);
  // The shape's pixels were last touched when the frame was cleared, long before: blending a
  // small shape (a grid cell) waited on each of its rows' first load, ~80% of the blend's
  // time. Its box is fetched now, while its coverage is worked out: 6-11k cycles less a cell,
  // triangle_formulas' draw 6% cheaper. A large shape's rows are long enough for the
  // hardware's own prefetch.
  if (const int x0 = std::max(0, static_cast<int>(left)),
      x1 = std::min(width_, static_cast<int>(left) + columns);
      x0 < x1 && std::size_t(x1 - x0) * 4 * (row1 - row0) <= kFetchedFillBytes)
    FetchRows(image, x0, x1, row0, row1, /*whole_rows=*/true);
  // Each edge adds, to the cells of each row it crosses, the signed area between it and the
  // cell's right side (the accumulation rasterizer of font-rs, after stb_truetype): a row's
  // running sum is then the area of the shape in each pixel, exact
  const std::size_t n = line.points.size();
  const float x_max = static_cast<float>(columns - 2);  // x stays in the shape's columns
  for (std::size_t i = 0; i < n; ++i) {
    Vec2f a = line.points[i], b = line.points[(i + 1) % n];
    if (a.y == b.y) continue;
    float dir = 1;
    if (a.y > b.y) std::swap(a, b), dir = -1;
    const float dxdy = (b.x - a.x) / (b.y - a.y);
    const float y_top = std::max(a.y, float(row0)), y_end = std::min(b.y, float(row1));
    if (y_top >= y_end) continue;
    float x = std::clamp(a.x + (y_top - a.y) * dxdy - left, 0.0f, x_max);
    for (int y = static_cast<int>(std::floor(y_top)); y < y_end; ++y) {
      float* acc = area_.data() + std::size_t(y - row0) * columns;
      const float dy = std::min(float(y + 1), y_end) - std::max(float(y), y_top);
      const float x_next = std::clamp(x + dxdy * dy, 0.0f, x_max), d = dy * dir;
      const float x0 = std::min(x, x_next), x1 = std::max(x, x_next);
      const float x0_floor = std::floor(x0);
      const int x0i = static_cast<int>(x0_floor);
      const float x1_ceil = std::ceil(x1);
      const int x1i = static_cast<int>(x1_ceil);
      if (x1i <= x0i + 1) {  // within one column: the trapezoid right of it, split at its middle
        const float mid = 0.5f * (x + x_next) - x0_floor;
        acc[x0i] += d - d * mid;
        acc[x0i + 1] += d * mid;
      } else {  // across columns: a triangle in the first, strips in between, the rest in the last
        const float s = 1.0f / (x1 - x0);
        const float f0 = x0 - x0_floor;
        const float a0 = 0.5f * s * (1 - f0) * (1 - f0);
        const float f1 = x1 - x1_ceil + 1;
        const float am = 0.5f * s * f1 * f1;
        acc[x0i] += d * a0;
        if (x1i == x0i + 2) {
          acc[x0i + 1] += d * (1 - a0 - am);
        } else {
          const float a1 = s * (1.5f - f0);
          acc[x0i + 1] += d * (a1 - a0);
          for (int xi = x0i + 2; xi < x1i - 1; ++xi) acc[xi] += d * s;
          const float a2 = a1 + (x1i - x0i - 3) * s;
          acc[x1i - 1] += d * (1 - a2 - am);
        }
        acc[x1i] += d * am;
      }
      x = x_next;
    }
  }
  // Each row's running sum is each pixel's coverage, blended row by row (FillRows)
  const int shift = static_cast<int>(left);
  const FillRowsJob job{area_.data(),
                        columns,
                        row0,
                        row1,
                        shift,
                        std::max(0, -shift),
                        std::min(columns, width_ - shift),
                        mask_.data(),
                        width_,
                        image.pixels.data(),
                        std::size_t(image.stride),
                        image.damage.known ? &image.damage : nullptr};
  const std::uint8_t* end = image.pixels.data() + image.pixels.size();
#if defined(__x86_64__)
  if (!portable && cpu::HasAvx512()) {
    (argb >> 24 == 255 ? FillRowsAvx512<true> : FillRowsAvx512<false>)(job, argb, end);
    return true;
  }
#endif
  PortableFillOps ops{argb, end};
  FillRows(job, ops);
  return true;
}

void LineRaster::draw(const Polyline& line, Image& image, bool portable) {
  if (!HasStroke(line)) return;
  const std::uint32_t argb = PremultipliedArgb(line.color);
  if (argb >> 24 == 0) return;
  resize(image);

  // The path's segments cut into pieces: one per segment, or the dashes' parts of each
  pieces_.clear();
  const std::size_t n = line.points.size();
  const std::size_t segments = line.closed ? n : n - 1;
  const auto end_of = [&](std::size_t i) { return line.points[(i + 1) % n]; };
  if (!(line.dash > 0)) {
    for (std::size_t i = 0; i < segments; ++i)
      pieces_.push_back(
          {line.points[i], end_of(i), !line.closed && i == 0, !line.closed && i + 1 == segments});
  } else {
    bool on = true;
    float left = line.dash;  // of the current dash or gap
    bool dash_starts = true;
    for (std::size_t i = 0; i < segments; ++i) {
      const Vec2f a = line.points[i], b = end_of(i), dir = b - a;
      const float length = std::sqrt(dir.x * dir.x + dir.y * dir.y);
      float at = 0;
      while (at < length) {
        const float step = std::min(left, length - at);
        const bool dash_ends = step >= left || (i + 1 == segments && at + step >= length);
        if (on)
          pieces_.push_back(
              {a + dir * (at / length), a + dir * ((at + step) / length), dash_starts, dash_ends});
        dash_starts = false;
        at += step, left -= step;
        if (left <= 0) on = !on, left = line.dash, dash_starts = true;
      }
    }
  }
  const float half_width = 0.5f * line.width;
  for (const Piece& piece : pieces_) cover(piece, half_width, portable, image);
  blend(argb, image, portable);
}

}  // namespace warpreel
