#include "render/dot_sprites.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "pixels/cpu.h"

namespace warpreel {
namespace {

// Coverage is exact along y (the chord length of each column) and a midpoint rule over this
// many columns per pixel along x: the error is far below one 8-bit step.
constexpr int kColumnsPerPixel = 32;

/// Adds the coverage of the disc of radius r centred at (cx, cy) to a size x size plane.
void AddDisc(double cx, double cy, double r, int size, double sign, std::vector<double>& plane) {
  if (r <= 0) return;
  const double weight = sign / kColumnsPerPixel;
  for (int px = 0; px < size; ++px) {
    for (int k = 0; k < kColumnsPerPixel; ++k) {
      const double dx = px + (k + 0.5) / kColumnsPerPixel - cx;
      if (std::abs(dx) >= r) continue;
      const double h = std::sqrt(r * r - dx * dx);
      const double top = cy - h, bottom = cy + h;
      const int first = std::max(0, static_cast<int>(std::floor(top)));
      const int last = std::min(size - 1, static_cast<int>(std::floor(bottom)));
      // A chord of length 0 or less (a row the column only touches) adds a zero, which
      // leaves any cell's value as it is (its sign too, as no cell is -0): no branch to
      // mispredict.
      for (int py = first; py <= last; ++py) {
        const double chord = std::min<double>(py + 1, bottom) - std::max<double>(py, top);
        plane[py * size + px] += std::max(chord, 0.0) * weight;
      }
    }
  }
}

#if defined(__x86_64__)
// GCC 12's double intrinsics start from _mm512_undefined_pd(), which -Wmaybe-uninitialized takes
// for a read of an uninitialised value (GCC bug 105593)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
/// Eight pixel columns' chords at one of kColumnsPerPixel positions across each pixel.
struct Column {
  __m512d top, bottom;
  __m256i first, last;
  int lo, hi;  // the rows any live lane reaches
  __mmask8 live;
};

/// Adds the chords of columns [0, count) to the cells of rows [py0, py0 + kRows) (those inside
/// the plane) and columns px0 + the lanes of inside, each row's sums in a register throughout.
/// Returns the next row.
template <int kRows>
WARPREEL_AVX512 inline int AddChords(const Column* columns, int count, int py0, int size, int px0,
                                     __mmask8 inside, __m512d weight, std::vector<double>& plane) {
  const int rows = std::min(kRows, size - py0);
  const __m512d zero = _mm512_setzero_pd();
  __m512d sum[kRows];
  for (int i = 0; i < kRows; ++i)
    sum[i] = i < rows ? _mm512_maskz_loadu_pd(inside, plane.data() + (py0 + i) * size + px0) : zero;
  for (int j = 0; j < count; ++j) {
    const Column& c = columns[j];
    if (c.hi < py0 || c.lo >= py0 + rows) continue;
    for (int i = 0; i < kRows; ++i) {
      const int py = py0 + i;
      const __m256i row = _mm256_set1_epi32(py);
      const __mmask8 adds = c.live & _mm256_cmp_epi32_mask(c.first, row, _MM_CMPINT_LE) &
                            _mm256_cmp_epi32_mask(row, c.last, _MM_CMPINT_LE);
      const __m512d chord = _mm512_sub_pd(_mm512_min_pd(c.bottom, _mm512_set1_pd(py + 1)),
                                          _mm512_max_pd(c.top, _mm512_set1_pd(py)));
      sum[i] = _mm512_mask_add_pd(sum[i], adds, sum[i],
                                  _mm512_mul_pd(_mm512_max_pd(zero, chord), weight));
    }
  }
  for (int i = 0; i < rows; ++i)
    _mm512_mask_storeu_pd(plane.data() + (py0 + i) * size + px0, inside, sum[i]);
  return py0 + rows;
}

/// AddDisc for eight pixel columns at a time, a lane each: every lane does its column's
/// operations in AddDisc's order (a cell only ever receives its own column's chords, k by k), and
/// the file is compiled without fused multiply-adds, so the same doubles. min_pd(a, b) is
/// a < b ? a : b and max_pd(a, b) is a > b ? a : b, so std::min(x, y) is min_pd(y, x) and
/// std::max(x, y) is max_pd(y, x), zeros' signs included. The columns' chords are found first,
/// then eight rows at a time take their 32 in registers: a cell read and written back once
/// instead of once a column (each write's masked load waited on the last one's masked store).
WARPREEL_AVX512 void AddDiscAvx512(double cx, double cy, double r, int size, double sign,
                                   std::vector<double>& plane) {
  if (r <= 0) return;
  const __m512d weight = _mm512_set1_pd(sign / kColumnsPerPixel);
  const __m512d vr = _mm512_set1_pd(r), r2 = _mm512_set1_pd(r * r);
  const __m512d vcx = _mm512_set1_pd(cx), vcy = _mm512_set1_pd(cy);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  Column columns[kColumnsPerPixel];
  for (int px0 = 0; px0 < size; px0 += 8) {
    const __mmask8 inside = static_cast<__mmask8>((1u << std::min(8, size - px0)) - 1);
    const __m512d px = _mm512_cvtepi32_pd(_mm256_add_epi32(_mm256_set1_epi32(px0), lanes));
    int count = 0;  // columns with a live lane, in k's order
    for (int k = 0; k < kColumnsPerPixel; ++k) {
      const __m512d dx =
          _mm512_sub_pd(_mm512_add_pd(px, _mm512_set1_pd((k + 0.5) / kColumnsPerPixel)), vcx);
      const __mmask8 live = inside & _mm512_cmp_pd_mask(_mm512_abs_pd(dx), vr, _CMP_LT_OQ);
      if (!live) continue;
      Column& c = columns[count++];
      const __m512d h = _mm512_maskz_sqrt_pd(live, _mm512_sub_pd(r2, _mm512_mul_pd(dx, dx)));
      c.top = _mm512_sub_pd(vcy, h), c.bottom = _mm512_add_pd(vcy, h);
      constexpr int kDown = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
      c.first = _mm256_max_epi32(_mm256_setzero_si256(),
                                 _mm512_cvttpd_epi32(_mm512_roundscale_pd(c.top, kDown)));
      c.last = _mm256_min_epi32(_mm256_set1_epi32(size - 1),
                                _mm512_cvttpd_epi32(_mm512_roundscale_pd(c.bottom, kDown)));
      c.lo = _mm512_mask_reduce_min_epi32(live, _mm512_castsi256_si512(c.first));
      c.hi = _mm512_mask_reduce_max_epi32(live, _mm512_castsi256_si512(c.last));
      c.live = live;
    }
    // Eight rows a step, or four where no more than four are left (the chords of rows past the
    // plane's are computed and masked off: no lane adds to them)
    for (int py0 = 0; py0 < size;)
      py0 = size - py0 > 4 ? AddChords<8>(columns, count, py0, size, px0, inside, weight, plane)
                           : AddChords<4>(columns, count, py0, size, px0, inside, weight, plane);
  }
}
#pragma GCC diagnostic pop
#endif

void AddDisc(double cx, double cy, double r, int size, double sign, std::vector<double>& plane,
             bool portable) {
#if defined(__x86_64__)
  if (!portable && cpu::HasAvx512()) return AddDiscAvx512(cx, cy, r, size, sign, plane);
#endif
  AddDisc(cx, cy, r, size, sign, plane);
}

/// The plane as bytes in the sprite's padded rows, from out on.
void ToBytes(const std::vector<double>& plane, int size, int pitch, std::uint8_t* out) {
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      // std::lround of c * 255 >= 0 (half away from zero), without its call: x - trunc(x) is
      // exact, by Sterbenz's lemma once x >= 1
      const double c = std::clamp(plane[y * size + x], 0.0, 1.0), v = c * 255;
      const int whole = static_cast<int>(v);
      out[std::size_t(y) * pitch + x] = static_cast<std::uint8_t>(whole + (v - whole >= 0.5));
    }
}

}  // namespace

DotSprite MakeDotSprite(int radius_q, int outline_q, int sx, int sy, bool portable) {
  assert(radius_q > 0 && outline_q >= 0);
  assert(0 <= sx && sx < kDotSubpixels && 0 <= sy && sy < kDotSubpixels);
  const double r = double(radius_q) / kDotSubpixels;
  const double half_rim = 0.5 * outline_q / kDotSubpixels;
  DotSprite sprite;
  // The centre lies in [reach, reach + 1), so a shape of extent r + half_rim fits on both sides.
  sprite.reach = static_cast<int>(std::ceil(r + half_rim));
  sprite.size = 2 * sprite.reach + 1;
  sprite.pitch = (sprite.size + kDotChunk - 1) / kDotChunk * kDotChunk;
  const int n = sprite.size;
  assert(n / kDotChunk + 1 <= 255);  // a span's chunks fit in a byte
  const double cx = sprite.reach + double(sx) / kDotSubpixels;
  const double cy = sprite.reach + double(sy) / kDotSubpixels;

  sprite.has_ring = outline_q > 0;
  const std::size_t plane_bytes = sprite.plane_bytes();
  sprite.bytes.assign((sprite.has_ring ? 2 : 1) * plane_bytes + 2 * std::size_t(n), 0);
  std::uint8_t* fill = sprite.bytes.data();
  std::uint8_t* ring = fill + plane_bytes;
  std::vector<double> plane(n * n, 0.0);
  AddDisc(cx, cy, r, n, 1, plane, portable);
  ToBytes(plane, n, sprite.pitch, fill);
  if (sprite.has_ring) {
    // An SVG stroke of width w on a circle of radius r covers r - w/2 < |x| < r + w/2.
    std::fill(plane.begin(), plane.end(), 0.0);
    AddDisc(cx, cy, r + half_rim, n, 1, plane, portable);
    AddDisc(cx, cy, r - half_rim, n, -1, plane, portable);
    ToBytes(plane, n, sprite.pitch, ring);
  }

  std::uint8_t* spans = sprite.bytes.data() + (sprite.has_ring ? 2 : 1) * plane_bytes;
  for (int y = 0; y < n; ++y) {
    int first = n, last = -1;
    for (int x = 0; x < n; ++x) {
      const std::size_t at = std::size_t(y) * sprite.pitch + x;
      if (fill[at] || (sprite.has_ring && ring[at])) first = std::min(first, x), last = x;
    }
    if (last >= 0) {
      spans[2 * y] = static_cast<std::uint8_t>(first / kDotChunk);
      spans[2 * y + 1] = static_cast<std::uint8_t>(last / kDotChunk + 1);
    }
  }
  return sprite;
}

const DotSprite* SharedDotSprites::get(int radius_q, int outline_q, int sx, int sy) {
  assert(radius_q > 0 && outline_q >= 0);
  const Shape* found = find(radius_q, outline_q);
  if (!found) {
    if (radius_q >= kRadii || bytes() > budget_) return nullptr;
    std::lock_guard lock(adding_);
    found = find(radius_q, outline_q);  // another thread's, added meanwhile
    if (!found) {
      int k = 0;
      while (k < kRims && shapes_[radius_q * kRims + k].load(std::memory_order_relaxed)) ++k;
      if (k == kRims) return nullptr;
      auto shape = std::make_unique<Shape>();
      shape->outline_q = outline_q;
      found = shape.get();
      owned_.push_back(std::move(shape));
      bytes_.fetch_add(sizeof(Shape), std::memory_order_relaxed);
      shapes_[radius_q * kRims + k].store(owned_.back().get(), std::memory_order_release);
    }
  }
  Slot& slot = const_cast<Shape*>(found)->slots[sy * kDotSubpixels + sx];
  std::uint8_t state = slot.state.load(std::memory_order_acquire);
  if (state == kEmpty && bytes() <= budget_ &&
      slot.state.compare_exchange_strong(state, kBuilding, std::memory_order_acquire)) {
    slot.sprite = MakeDotSprite(radius_q, outline_q, sx, sy);
    bytes_.fetch_add(slot.sprite.bytes.size(), std::memory_order_relaxed);
    slot.state.store(kBuilt, std::memory_order_release);
    return &slot.sprite;
  }
  // Another thread builds it: a few microseconds, unless that thread has lost its core (the
  // workers run at the lowest priority, beside x264's threads). Past about a build's time the
  // caller builds a copy of its own instead of waiting on: the workers draw frames in step and
  // need the same new sprites together, and their waits were 1.4% of importance_sampling's CPU.
  constexpr int kMaxSpins = 256;  // ~5 us of pauses
  for (int spins = 0; state == kBuilding; ++spins) {
    if (spins == kMaxSpins) return nullptr;
#if defined(__x86_64__)
    _mm_pause();
#endif
    state = slot.state.load(std::memory_order_acquire);
  }
  return state == kBuilt ? &slot.sprite : nullptr;
}

const DotSprite& DotSprites::get(int radius_q, int outline_q, int sx, int sy) {
  assert(radius_q > 0 && outline_q >= 0);
  if (shared_) {
    // Built by any rasterizer of the render: found with no lock and no table of this cache's
    // own (whose lookup was three dependent loads more a dot: importance_sampling's dots,
    // nearly all of their own radius, 0.93-0.96 of its draw and conversion)
    if (const DotSprite* s = shared_->built(radius_q, outline_q, sx, sy)) return *s;
    if (const DotSprite* s = shared_->get(radius_q, outline_q, sx, sy)) return *s;
  }
  if (bytes_ > budget_) {
    by_radius_.clear();
    bytes_ = 0;
    ++generation_;
  }
  Shape* shape = const_cast<Shape*>(find(radius_q, outline_q));
  if (!shape) {
    if (std::size_t(radius_q) >= by_radius_.size()) by_radius_.resize(radius_q + 1);
    shape = by_radius_[radius_q]
                .emplace_back(Outlined{outline_q, std::make_unique<Shape>()})
                .shape.get();
    bytes_ += shape->offsets.size() * sizeof(DotSprite);
  }
  DotSprite& sprite = shape->offsets[sy * kDotSubpixels + sx];
  if (sprite.size == 0) {
    sprite = MakeDotSprite(radius_q, outline_q, sx, sy);
    bytes_ += sprite.bytes.size();
  }
  return sprite;
}

}  // namespace warpreel
