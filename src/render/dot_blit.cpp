#include "render/dot_blit.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "math/per_thread.h"
#include "render/blend_avx512.h"
#include "render/raster_color.h"

namespace warpreel {
namespace {

constexpr int kChunkBytes = 4 * kDotChunk;

/// A premultiplied colour as the bytes of kDotChunk ARGB32 pixels in memory order (b, g, r, a
/// on little-endian machines), and its alpha repeated in every byte.
struct ChunkColor {
  alignas(16) std::uint8_t channel[kChunkBytes];
  alignas(16) std::uint8_t alpha[kChunkBytes];
  bool visible = false;
};

ChunkColor Pack(std::uint32_t argb) {
  const std::uint32_t a = argb >> 24;
  ChunkColor packed;
  for (int i = 0; i < kDotChunk; ++i) std::memcpy(packed.channel + 4 * i, &argb, 4);
  std::fill_n(packed.alpha, kChunkBytes, std::uint8_t(a));
  packed.visible = a > 0;
  return packed;
}

/// OverByte for whole chunks, a pixel's coverage for its four bytes: a fixed trip count, so -O2
/// turns it into straight vector code.
inline void OverChunk(std::uint8_t* __restrict d, const std::uint8_t* __restrict cover,
                      const ChunkColor& __restrict s) {
  for (int i = 0; i < kChunkBytes; ++i)
    d[i] = OverByte(d[i], cover[i / 4], s.channel[i], s.alpha[i]);
}

/// OverByte for the first `pixels` pixels of a chunk (one cut by the image's edge).
inline void OverPart(std::uint8_t* d, const std::uint8_t* cover, const ChunkColor& s, int pixels) {
  for (int i = 0; i < 4 * pixels; ++i)
    d[i] = OverByte(d[i], cover[i / 4], s.channel[i], s.alpha[i]);
}

/// Blends sprite s with its top-left pixel at (x0, y0), clipped to the image: the fill, then
/// the rim over it, chunk by chunk while the pixels are in cache. Whole chunks go through
/// full(d, at), at the chunk's first pixel in the sprite's planes; always inlined, so that
/// the AVX2 caller's full() is inlined too.
template <class Full>
[[gnu::always_inline]] inline void ForEachChunk(const DotSprite& s, int x0, int y0,
                                                const ChunkColor& fill, const ChunkColor& rim,
                                                Image& image, Full full) {
  const int row_begin = std::max(0, -y0), row_end = std::min(s.size, image.height - y0);
  const bool has_ring = s.has_ring;
  if (x0 >= 0 && x0 + s.pitch <= image.width && row_begin == 0 && row_end == s.size) {
    // Inside the image: every chunk of every row, whether covered or not (a chunk of coverage
    // 0 keeps its pixels exactly), so that the loops' trip counts are the sprite's alone and
    // the same for every dot of a batch: no branch to mispredict
    const int chunks = s.pitch / kDotChunk;
    std::uint8_t* row = image.pixels.data() + std::size_t(y0) * image.stride + 4 * x0;
    for (int sy = 0; sy < s.size; ++sy, row += image.stride)
      for (int chunk = 0; chunk < chunks; ++chunk)
        full(row + 4 * kDotChunk * chunk, std::size_t(sy) * s.pitch + chunk * kDotChunk);
    return;
  }
  for (int sy = row_begin; sy < row_end; ++sy) {
    std::uint8_t* row = image.pixels.data() + std::size_t(y0 + sy) * image.stride;
    const std::size_t sprite_row = std::size_t(sy) * s.pitch;
    for (int chunk = s.span_begin(sy); chunk < s.span_end(sy); ++chunk) {
      const int sx = chunk * kDotChunk, x = x0 + sx;
      const std::size_t at = sprite_row + sx;
      if (x >= 0 && x + kDotChunk <= image.width) {
        full(row + 4 * x, at);
        continue;
      }
      // A chunk across the image's left or right edge: blend only its pixels inside.
      const int begin = std::max(0, -x), end = std::min(kDotChunk, image.width - x);
      if (begin >= end) continue;
      std::uint8_t* d = row + 4 * (x + begin);
      OverPart(d, s.fill() + at + begin, fill, end - begin);
      if (has_ring) OverPart(d, s.ring() + at + begin, rim, end - begin);
    }
  }
}

void BlitSprite(const DotSprite& s, int x0, int y0, const ChunkColor& fill, const ChunkColor& rim,
                Image& image) {
  const bool has_ring = s.has_ring;
  ForEachChunk(s, x0, y0, fill, rim, image, [&](std::uint8_t* d, std::size_t at) {
    OverChunk(d, s.fill() + at, fill);
    if (has_ring) OverChunk(d, s.ring() + at, rim);
  });
}

#if defined(__x86_64__)
// The same arithmetic as OverByte on a chunk's 16 bytes widened to 16 bits in one AVX2
// register (SSE2 needs two), the fill and the rim blended before the pixels are stored again.

/// Div255 as avx512::Div255 computes it (the same integers, in two steps instead of four).
WARPREEL_AVX2 inline __m256i Div255x16(__m256i x) {
  return _mm256_mulhi_epu16(_mm256_add_epi16(x, _mm256_set1_epi16(128)), _mm256_set1_epi16(257));
}

WARPREEL_AVX2 inline __m256i Widen(const std::uint8_t* p) {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}

/// A chunk's four coverage bytes, each spread over its pixel's four words.
WARPREEL_AVX2 inline __m256i Spread(const std::uint8_t* p) {
  std::int32_t bytes;
  std::memcpy(&bytes, p, 4);
  const __m128i spread = _mm_shuffle_epi8(
      _mm_cvtsi32_si128(bytes), _mm_setr_epi8(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3));
  return _mm256_cvtepu8_epi16(spread);
}

WARPREEL_AVX2 inline __m256i Over16(__m256i d, __m256i c, __m256i s, __m256i a) {
  const __m256i keep =
      _mm256_sub_epi16(_mm256_set1_epi16(255), Div255x16(_mm256_mullo_epi16(c, a)));
  return _mm256_add_epi16(Div255x16(_mm256_mullo_epi16(c, s)),
                          Div255x16(_mm256_mullo_epi16(d, keep)));
}

/// Over16 for an opaque source (a = 255, where Div255(c a) is c exactly).
WARPREEL_AVX2 inline __m256i OverOpaque16(__m256i d, __m256i c, __m256i s) {
  const __m256i keep = _mm256_sub_epi16(_mm256_set1_epi16(255), c);
  return _mm256_add_epi16(Div255x16(_mm256_mullo_epi16(c, s)),
                          Div255x16(_mm256_mullo_epi16(d, keep)));
}

// The fill blended as Over16, or OverOpaque16 for opaque dots, then the rim as Over16: the
// integers of OverByte
template <bool kOpaque>
WARPREEL_AVX2 void BlitSpriteAvx2(const DotSprite& s, int x0, int y0, const ChunkColor& fill,
                                  const ChunkColor& rim, Image& image) {
  const __m256i fill_s = Widen(fill.channel), fill_a = Widen(fill.alpha);
  const __m256i rim_s = Widen(rim.channel), rim_a = Widen(rim.alpha);
  const bool has_ring = s.has_ring;
  const std::uint8_t *cover = s.fill(), *ring = s.ring();
  ForEachChunk(s, x0, y0, fill, rim, image, [&](std::uint8_t* d, std::size_t at) WARPREEL_AVX2 {
    __m256i px = kOpaque ? OverOpaque16(Widen(d), Spread(cover + at), fill_s)
                         : Over16(Widen(d), Spread(cover + at), fill_s, fill_a);
    if (has_ring) px = Over16(px, Spread(ring + at), rim_s, rim_a);
    // Values are <= 255: pack the two 128-bit halves' words into 16 bytes
    const __m256i bytes = _mm256_permute4x64_epi64(_mm256_packus_epi16(px, px), 0x08);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(d), _mm256_castsi256_si128(bytes));
  });
}

// (function objects rather than lambdas: a captureless lambda's conversion to a function pointer
// would return a 512-bit vector under the default ABI, which GCC warns of)
// (a full step: 32 bytes of the image, eight pixels' coverage)
struct FullStep {
  WARPREEL_AVX512 __m512i operator()(const std::uint8_t* p) const { return avx512::Widen32(p); }
  WARPREEL_AVX512 __m512i spread(const std::uint8_t* p) const { return avx512::Spread8(p); }
};
// (a half step: 16 bytes, four pixels)
struct HalfStep {
  WARPREEL_AVX512 __m512i operator()(const std::uint8_t* p) const { return avx512::Widen16(p); }
  WARPREEL_AVX512 __m512i spread(const std::uint8_t* p) const { return avx512::Spread4(p); }
};

// A sprite wholly inside the image, eight pixels (a 512-bit register of 16-bit words) at a time,
// a row's last four as a half step: half the steps of the AVX2 loop for the small dots of a
// dense diagram (a 7-pixel sprite's row is one step). The same integers as Over16/OverOpaque16.
// Plain loads and stores, not masked ones: those were slower after the previous dot's stores to
// the same pixels. (The pack is the zero-masked form with every lane kept: GCC 12 warns of the
// plain form's undefined pass-through operand.)
template <bool kOpaque>
WARPREEL_AVX512 void BlitInsideAvx512(const DotSprite& s, int x0, int y0, std::uint32_t argb,
                                      std::uint32_t rim_argb, Image& image) {
  namespace v = avx512;
  const v::Color fill = v::ColorOf(argb), rim = v::ColorOf(rim_argb);
  const bool has_ring = s.has_ring;
  const int full = s.pitch / 8;
  const bool half = s.pitch % 8 != 0;
  // A step of eight pixels, or the row's last four as a half step: the sprite's planes are read
  // no further than the row's pitch (the last row's end is the end of the plane)
  // (the planes' addresses in locals: the stores to the image could alias the vectors'
  // members, so the compiler would load them again for every step)
  const std::uint8_t *cover = s.fill(), *ring = s.ring();
  const auto blend = [&](std::uint8_t* d, std::size_t at, auto step) WARPREEL_AVX512 {
    __m512i px = v::Over<kOpaque>(step(d), step.spread(cover + at), fill);
    if (has_ring) px = v::Over<false>(px, step.spread(ring + at), rim);
    return _mm512_maskz_cvtepi16_epi8(~__mmask32(0), px);
  };
  std::uint8_t* row = image.pixels.data() + std::size_t(y0) * image.stride + 4 * x0;
  for (int sy = 0; sy < s.size; ++sy, row += image.stride) {
    const std::size_t at = std::size_t(sy) * s.pitch;
    for (int step = 0; step < full; ++step) {
      std::uint8_t* d = row + 32 * step;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(d), blend(d, at + 8 * step, FullStep{}));
    }
    if (half) {
      std::uint8_t* d = row + 32 * full;
      _mm_storeu_si128(reinterpret_cast<__m128i*>(d),
                       _mm256_castsi256_si128(blend(d, at + 8 * full, HalfStep{})));
    }
  }
}

// GCC 12's float intrinsics start from _mm512_undefined_ps(), which -Wmaybe-uninitialized takes
// for a read of an uninitialised value (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
/// PremultipliedArgbFast for four dots at a time, the same operations lane by lane: the products
/// by 255 in float, clamped (max with 0 first, so NaN is 0), rounded through double, then each
/// channel times the alpha byte, Div255 (in 32-bit lanes, where its 16-bit sums do not
/// overflow either). Returns how many dots it converted (a multiple of four).
WARPREEL_AVX512 std::size_t ArgbOfDotsAvx512(const Dot* dots, std::size_t n, std::uint32_t* out) {
  const __m512 scale = _mm512_set1_ps(255.0f), zero = _mm512_setzero_ps();
  const __m512d half = _mm512_set1_pd(0.5);
  // bytes r, g, b, a of each dot to the word's memory order b, g, r, a
  const __m128i order = _mm_setr_epi8(2, 1, 0, 3, 6, 5, 4, 7, 10, 9, 8, 11, 14, 13, 12, 15);
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    __m512 c = _mm512_castps128_ps512(_mm_loadu_ps(&dots[i].color.r));
    c = _mm512_insertf32x4(c, _mm_loadu_ps(&dots[i + 1].color.r), 1);
    c = _mm512_insertf32x4(c, _mm_loadu_ps(&dots[i + 2].color.r), 2);
    c = _mm512_insertf32x4(c, _mm_loadu_ps(&dots[i + 3].color.r), 3);
    const __m512 v = _mm512_min_ps(_mm512_max_ps(_mm512_mul_ps(c, scale), zero), scale);
    const __m256i low =
        _mm512_cvttpd_epi32(_mm512_add_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(v)), half));
    const __m256i high = _mm512_cvttpd_epi32(_mm512_add_pd(
        _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1))), half));
    const __m512i bytes = _mm512_inserti64x4(_mm512_castsi256_si512(low), high, 1);
    const __m512i alpha = _mm512_shuffle_epi32(bytes, _MM_PERM_DDDD);
    const __m512i x = _mm512_add_epi32(_mm512_mullo_epi32(bytes, alpha), _mm512_set1_epi32(128));
    const __m512i premultiplied =
        _mm512_srli_epi32(_mm512_add_epi32(x, _mm512_srli_epi32(x, 8)), 8);
    const __m512i channels = _mm512_mask_blend_epi32(__mmask16(0x8888), premultiplied, bytes);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + i),
                     _mm_shuffle_epi8(_mm512_cvtepi32_epi8(channels), order));
  }
  return i;
}
#pragma GCC diagnostic pop

void BlitAvx2(const DotSprite& s, int x0, int y0, const ChunkColor& fill, const ChunkColor& rim,
              Image& image) {
  (fill.alpha[0] == 255 ? BlitSpriteAvx2<true> : BlitSpriteAvx2<false>)(s, x0, y0, fill, rim,
                                                                        image);
}

/// Blends s with the AVX-512 loop and returns true if it lies wholly inside the image.
bool BlitInside(const DotSprite& s, int x0, int y0, std::uint32_t argb, std::uint32_t rim_argb,
                Image& image) {
  if (!(x0 >= 0 && x0 + s.pitch <= image.width && y0 >= 0 && y0 + s.size <= image.height))
    return false;
  (argb >> 24 == 255 ? BlitInsideAvx512<true> : BlitInsideAvx512<false>)(s, x0, y0, argb, rim_argb,
                                                                         image);
  return true;
}

bool HasAvx2() {
  return cpu::HasAvx2();
}
#else
void BlitAvx2(const DotSprite& s, int x0, int y0, const ChunkColor& fill, const ChunkColor& rim,
              Image& image) {
  BlitSprite(s, x0, y0, fill, rim, image);
}
bool HasAvx2() {
  return false;
}
bool BlitInside(const DotSprite&, int, int, std::uint32_t, std::uint32_t, Image&) {
  return false;
}
#endif

/// v in 1/kDotSubpixels px, at least one step (a dot never vanishes by rounding).
int Quantise(float v) {
  return std::max(1, static_cast<int>(RoundNearest(v * kDotSubpixels)));
}

}  // namespace

void ArgbOfDots(const std::vector<Dot>& dots, std::vector<std::uint32_t>& argb, BlitPath path) {
  argb.resize(dots.size());
  std::size_t done = 0;
#if defined(__x86_64__)
  if (path == BlitPath::Fastest && cpu::HasAvx512())
    done = ArgbOfDotsAvx512(dots.data(), dots.size(), argb.data());
#endif
  for (std::size_t i = done; i < dots.size(); ++i) argb[i] = PremultipliedArgbFast(dots[i].color);
}

void BlitDots(const DotBatch& batch, Image& image, DotSprites& sprites, BlitPath path) {
  const bool avx2 = path != BlitPath::Portable && HasAvx2();
#if defined(__x86_64__)
  const bool avx512 = path == BlitPath::Fastest && cpu::HasAvx512();
#else
  const bool avx512 = false;
#endif
  const bool track = image.damage.known;
  const ChunkColor rim = Pack(PremultipliedArgb(batch.outline_color));
  const float outline =
      batch.outline > 0 && rim.visible ? std::min(batch.outline, kMaxDotRadius) : 0;
  const int outline_q = outline > 0 ? Quantise(outline) : 0;
  std::uint32_t rim_argb;
  std::memcpy(&rim_argb, rim.channel, 4);
  // A dot to draw: its sprite's key and its place, worked out ahead of its blend.
  struct Planned {
    bool drawn = false;
    int radius_q, sx, sy, ix, iy;
    std::uint32_t argb;
    const DotSprite* sprite;  ///< valid while sprites.generation() is generation
    std::uint64_t generation;
  };
  // The dots' colours as premultiplied words first, four at a time where the CPU can (one at a
  // time, each was 6-8% of drawing ggx and triangle)
  std::vector<std::uint32_t>& argbs = PerThread<std::vector<std::uint32_t>, struct ArgbScratch>();
  ArgbOfDots(batch.dots, argbs, path);
  const auto plan = [&](std::size_t i) {
    const Dot& dot = batch.dots[i];
    Planned p;
    if (!(dot.radius > 0) || !std::isfinite(dot.p.x) || !std::isfinite(dot.p.y)) return p;
    p.argb = argbs[i];
    if (p.argb >> 24 == 0 && outline_q == 0) return p;
    const float radius = std::min(dot.radius, kMaxDotRadius);
    // Reject far-away dots in float, before any conversion to int could overflow.
    const float extent = radius + 0.5f * outline + 1;
    if (dot.p.x + extent < 0 || dot.p.x - extent > image.width || dot.p.y + extent < 0 ||
        dot.p.y - extent > image.height)
      return p;
    const long qx = RoundNearest(dot.p.x * kDotSubpixels);
    const long qy = RoundNearest(dot.p.y * kDotSubpixels);
    // kDotSubpixels is 16: an arithmetic shift is the floor division, the mask its remainder.
    static_assert(kDotSubpixels == 16);
    p.ix = static_cast<int>(qx >> 4), p.iy = static_cast<int>(qy >> 4);
    p.radius_q = Quantise(radius), p.sx = int(qx & 15), p.sy = int(qy & 15);
    p.drawn = true;
    return p;
  };
  // Dots land all over a frame and over sprites far larger than the cache, so each one's pixels
  // and coverage would be a wait on memory. A dot is planned kPlan dots ahead of its blend, and
  // its sprite's header fetched; kAhead dots ahead its sprite is looked up (built if new), and
  // its coverage and its rows of the image fetched, while earlier dots are blended.
  constexpr std::size_t kAhead = 6, kPlan = 2 * kAhead, kRing = 16;
  static_assert(kPlan < kRing);
  Planned ring[kRing];
  const std::size_t n = batch.dots.size();
  const auto fetch = [&](Planned& p) {
    if (!p.drawn) return;
    p.sprite = &sprites.get(p.radius_q, outline_q, p.sx, p.sy);
    p.generation = sprites.generation();
    const DotSprite& s = *p.sprite;
    const int x0 = std::max(0, p.ix - s.reach), x1 = std::min(image.width, p.ix - s.reach + s.size);
    const int y0 = std::max(0, p.iy - s.reach),
              y1 = std::min(image.height, p.iy - s.reach + s.size);
    FetchRows(image, x0, x1, y0, y1);
    // The coverage too, but not big dots': their rows are long enough for the hardware's own
    // prefetch, and they would evict the other dots' lines
    constexpr std::size_t kMaxFetch = 1024;
    if (s.plane_bytes() > kMaxFetch) return;
    const std::size_t planes = (s.has_ring ? 2 : 1) * s.plane_bytes();
    const std::uint8_t* bytes = s.bytes.data();
    for (std::size_t at = 0; at < planes; at += 64) __builtin_prefetch(bytes + at);
    __builtin_prefetch(bytes + planes - 1);
  };
  for (std::size_t i = 0; i < std::min(kPlan, n); ++i) {
    ring[i % kRing] = plan(i);
    if (i < kAhead) fetch(ring[i % kRing]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (i + kPlan < n) {
      Planned& p = ring[(i + kPlan) % kRing] = plan(i + kPlan);
      if (const DotSprite* slot =
              p.drawn ? sprites.slot(p.radius_q, outline_q, p.sx, p.sy) : nullptr) {
        __builtin_prefetch(slot);
        __builtin_prefetch(reinterpret_cast<const char*>(slot) + sizeof(DotSprite) - 1);
      }
    }
    if (i + kAhead < n) fetch(ring[(i + kAhead) % kRing]);
    Planned& p = ring[i % kRing];
    if (!p.drawn) continue;
    // A later dot's lookup may have started the cache over since this one's
    if (p.generation != sprites.generation())
      p.sprite = &sprites.get(p.radius_q, outline_q, p.sx, p.sy);
    const DotSprite& s = *p.sprite;
    const int x0 = p.ix - s.reach, y0 = p.iy - s.reach;
    if (!(avx512 && BlitInside(s, x0, y0, p.argb, rim_argb, image)))
      (avx2 ? BlitAvx2 : BlitSprite)(s, x0, y0, Pack(p.argb), rim, image);
    if (track) image.damage.mark(x0, y0, x0 + s.pitch, y0 + s.size);
  }
}

}  // namespace warpreel
