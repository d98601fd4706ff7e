#include "render/stroke_masks.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/blend_avx512.h"
#include "render/dot_sprites.h"
#include "render/raster_color.h"
#include "render/raster_text.h"

namespace warpreel {
namespace {

std::uint64_t Mix(std::uint64_t h, std::uint32_t v) {
  return (h ^ v) * 0x100000001b3ull;  // FNV-1a, a word at a time
}

std::uint32_t Bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

#if defined(__x86_64__)
/// A run of n pixels of coverage cover blended with colour argb, eight at a time: each coverage
/// byte is spread over its pixel's four bytes (times 0x01010101 in a 32-bit lane). The pixels
/// are read with a plain load wherever 32 bytes lie before end (a masked load waited on the
/// stores before it: 73-84% of this loop's samples in the line blends of triangle and
/// triangle_formulas); the store stays masked, so only the run's pixels are written.
template <bool kOpaque>
WARPREEL_AVX512 void BlendRunAvx512(std::uint8_t* d, const std::uint8_t* cover, int n,
                                    std::uint32_t argb, const std::uint8_t* end) {
  namespace v = avx512;
  const v::Color color = v::ColorOf(argb);
  for (int x = 0; x < n; x += 8) {
    const int left = std::min(8, n - x);
    const __mmask8 pixels = static_cast<__mmask8>((1u << left) - 1);
    const __mmask32 bytes = static_cast<__mmask32>((std::uint64_t(1) << (4 * left)) - 1);
    const __m256i spread =
        _mm256_mullo_epi32(_mm256_cvtepu8_epi32(_mm_maskz_loadu_epi8(pixels, cover + x)),
                           _mm256_set1_epi32(0x01010101));
    std::uint8_t* p = d + 4 * x;
    const __m512i under = end - p >= 32 ? v::Widen32(p) : v::Widen(p, bytes);
    v::Store(p, bytes, v::Over<kOpaque>(under, _mm512_cvtepu8_epi16(spread), color));
  }
}
#endif

std::uint64_t HashShape(const Polyline& line) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (Vec2f p : line.points) h = Mix(Mix(h, Bits(p.x)), Bits(p.y));
  return Mix(Mix(Mix(h, Bits(line.width)), Bits(line.dash)), line.closed ? 1 : 0);
}

/// The same line but for its colour: the same coverage.
bool SameShape(const Polyline& a, const Polyline& b) {
  return a.points == b.points && a.width == b.width && a.closed == b.closed && a.dash == b.dash;
}

}  // namespace

void BlendCoverage(std::uint8_t* d, const std::uint8_t* cover, int n, std::uint32_t argb,
                   const std::uint8_t* end, bool portable) {
  const std::uint8_t a = argb >> 24;
#if defined(__x86_64__)
  if (!portable && cpu::HasAvx512()) {
    (a == 255 ? BlendRunAvx512<true> : BlendRunAvx512<false>)(d, cover, n, argb, end);
    return;
  }
#endif
  std::uint8_t channel[4];
  std::memcpy(channel, &argb, 4);
  for (int x = 0; x < n; ++x, d += 4)
    for (int k = 0; k < 4; ++k) d[k] = OverByte(d[k], cover[x], channel[k], a);
}

void BlendConstant(std::uint8_t* d, int n, std::uint8_t coverage, std::uint32_t argb) {
  if (n <= 0 || coverage == 0) return;
  const OverTerms t = TermsOf(coverage, argb);
  for (int x = 0; x < n; ++x, d += 4)
    for (int k = 0; k < 4; ++k)
      d[k] = static_cast<std::uint8_t>(t.share[k] + Div255(d[k] * t.keep));
}

std::vector<CoverageRun> CoverageRuns(const std::uint8_t* coverage, int stride, int width,
                                      int height, int max_gap) {
  std::vector<CoverageRun> runs;
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = coverage + std::size_t(y) * stride;
    for (int x = 0; x < width;) {
      if (row[x] == 0) {
        ++x;
        continue;
      }
      int last = x;
      for (int k = x + 1; k < width && k - last <= max_gap + 1; ++k)
        if (row[k] != 0) last = k;
      runs.push_back({y, x, last + 1});
      x = last + 1;
    }
  }
  return runs;
}

void BlendCoverageRuns(Image& image, const std::uint8_t* coverage, int stride,
                       const std::vector<CoverageRun>& runs, int x0, int y0, std::uint32_t argb) {
  if (argb >> 24 == 0) return;  // "over" with nothing: every pixel as it was
  const std::uint8_t* end = image.pixels.data() + image.pixels.size();
  for (const CoverageRun& run : runs) {
    const long y = long(y0) + run.y;
    const long a = std::max(long(x0) + run.x0, 0L),
               b = std::min(long(x0) + run.x1, long(image.width));
    if (y < 0 || y >= image.height || a >= b) continue;
    BlendCoverage(image.pixels.data() + std::size_t(y) * image.stride + 4 * std::size_t(a),
                  coverage + std::size_t(run.y) * stride + (a - x0), int(b - a), argb, end);
  }
}

PixelBox StrokeReach(const Polyline& line, int width, int height) {
  const auto [lo, hi] = BoundsOf(line);
  const double pad = 2.0 * line.width + 1;
  const auto floor_to = [](double v, int limit) {
    return static_cast<int>(std::clamp(std::floor(v), 0.0, double(limit)));
  };
  const auto ceil_to = [](double v, int limit) {
    return static_cast<int>(std::clamp(std::ceil(v), 0.0, double(limit)));
  };
  return {floor_to(lo.x - pad, width), floor_to(lo.y - pad, height), ceil_to(hi.x + pad, width),
          ceil_to(hi.y + pad, height)};
}

std::vector<PixelBox> StrokeMasks::Touched(const Mask& m) {
  constexpr int kBand = Damage::kTileHeight, kColumn = Damage::kTileWidth;
  std::vector<PixelBox> boxes, band;
  const auto flush = [&] {
    std::sort(band.begin(), band.end(),
              [](const PixelBox& a, const PixelBox& b) { return a.x0 < b.x0; });
    for (const PixelBox& box : band)
      if (!boxes.empty() && boxes.back().y0 == box.y0 &&
          box.x0 / kColumn <= (boxes.back().x1 - 1) / kColumn) {
        PixelBox& last = boxes.back();
        last.x1 = std::max(last.x1, box.x1), last.y1 = std::max(last.y1, box.y1);
      } else {
        boxes.push_back(box);
      }
    band.clear();
  };
  int current = -1;
  for (const CoverageRun& run : m.runs) {  // in row order
    const int y = m.y0 + run.y, b = y / kBand;
    if (b != current) flush(), current = b;
    band.push_back({m.x0 + run.x0, b * kBand, m.x0 + run.x1, y + 1});
  }
  flush();
  return boxes;
}

const StrokeMasks::Mask* StrokeMasks::find_or_build(const Polyline& line, const PixelBox& box) {
  const std::uint64_t hash = HashShape(line);
  for (Mask& m : masks_)
    if (m.hash == hash && m.x0 == box.x0 && m.y0 == box.y0 && m.width == box.x1 - box.x0 &&
        m.height == box.y1 - box.y0 && SameShape(m.shape, line)) {
      m.used = frame_;
      return &m;
    }
  Mask m;
  m.hash = hash;
  m.shape = line;
  m.x0 = box.x0, m.y0 = box.y0, m.width = box.x1 - box.x0, m.height = box.y1 - box.y0;
  m.used = frame_;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, m.width, m.height);
  cairo_t* cr = cairo_create(surface);
  // An integer shift keeps every point's place in its pixel: the coverage of a stroke made
  // straight onto the frame, as the context there is set up
  cairo_translate(cr, -m.x0, -m.y0);
  TracePolyline(cr, line);
  cairo_set_source_rgba(cr, 0, 0, 0, 1);
  cairo_stroke(cr);
  cairo_surface_flush(surface);
  m.stride = cairo_image_surface_get_stride(surface);
  const std::uint8_t* data = cairo_image_surface_get_data(surface);
  const bool ok = cairo_status(cr) == CAIRO_STATUS_SUCCESS && data;
  if (ok) m.coverage.assign(data, data + std::size_t(m.stride) * m.height);
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  if (!ok) return nullptr;
  m.runs = CoverageRuns(m.coverage.data(), m.stride, m.width, m.height, /*max_gap=*/0);
  m.touched = Touched(m);
  masks_.push_back(std::move(m));
  return &masks_.back();
}

bool StrokeMasks::draw(const Polyline& line, Image& image, bool portable) {
  const PixelBox box = StrokeReach(line, image.width, image.height);
  if (box.pixels() > kMaxPixels) return false;
  const Mask* m = find_or_build(line, box);
  if (!m) return false;
  if (m->width <= 0 || m->height <= 0) return true;  // wholly outside the frame
  // The colour premultiplied, in the bytes' memory order (as the dot blitter packs it)
  const std::uint32_t argb = PremultipliedArgb(line.color);
  const std::uint8_t a = argb >> 24;
  if (a == 0) return true;
  // A run's pixels and coverage are on rows of their own (a thin ring's runs are a few pixels
  // each, on rows far apart in memory): those of the run kAhead runs on are fetched while this
  // one is blended
  constexpr std::size_t kAhead = 8;
  const auto pixels = [&](const CoverageRun& run) {
    return image.pixels.data() + std::size_t(m->y0 + run.y) * image.stride + 4 * (m->x0 + run.x0);
  };
  const auto coverage = [&](const CoverageRun& run) {
    return m->coverage.data() + std::size_t(run.y) * m->stride + run.x0;
  };
  const std::size_t runs = m->runs.size();
  for (std::size_t k = 0; k < runs; ++k) {
    if (k + kAhead < runs) {
      const CoverageRun& ahead = m->runs[k + kAhead];
      const int y = m->y0 + ahead.y;
      FetchRows(image, m->x0 + ahead.x0, m->x0 + ahead.x1, y, y + 1);
      __builtin_prefetch(coverage(ahead));
    }
    const CoverageRun& run = m->runs[k];
    BlendCoverage(pixels(run), coverage(run), run.x1 - run.x0, argb,
                  image.pixels.data() + image.pixels.size(), portable);
  }
  if (image.damage.known)
    for (const PixelBox& box : m->touched) image.damage.mark(box.x0, box.y0, box.x1, box.y1);
  return true;
}

void StrokeMasks::end_frame() {
  std::erase_if(masks_, [this](const Mask& m) { return m.used + 1 < frame_; });
  ++frame_;
}

}  // namespace warpreel
