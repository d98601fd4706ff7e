#include "render/raster.h"

#include <cairo.h>
#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "pixels/cpu.h"
#include "pixels/pages.h"
#include "render/dot_blit.h"
#include "render/dot_sprites.h"
#include "render/line_raster.h"
#include "render/png_memory.h"
#include "render/raster_text.h"
#include "render/stroke_masks.h"

namespace warpreel {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

// Larger frames than 16k x 16k are a mistake in a scene, not a picture.
constexpr int kMaxSide = 16384;

bool Finite(Vec2f p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// A Cairo image surface over image's own pixels (no copy).
SurfacePtr SurfaceOver(const Image& image) {
  // Cairo only reads the pixels when it writes a PNG; the const_cast never leads to a write.
  SurfacePtr surface(cairo_image_surface_create_for_data(
      const_cast<unsigned char*>(image.pixels.data()), CAIRO_FORMAT_ARGB32, image.width,
      image.height, image.stride));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        fmt::format("cannot create a {}x{} Cairo surface: {}", image.width, image.height,
                    cairo_status_to_string(cairo_surface_status(surface.get()))));
  return surface;
}

/// Strokes line (HasStroke) straight onto the frame.
void DrawPolyline(cairo_t* cr, const Polyline& line, Damage& damage) {
  TracePolyline(cr, line);
  SetSourceColor(cr, line.color);
  cairo_stroke(cr);
  const PixelBox box = StrokeReach(line, damage.width, damage.height);
  damage.mark(box.x0, box.y0, box.x1, box.y1);
}

void DrawRect(cairo_t* cr, const Rect& rect, Damage& damage) {
  if (!Finite(rect.p0) || !Finite(rect.p1)) return;
  const double x = std::min(rect.p0.x, rect.p1.x), y = std::min(rect.p0.y, rect.p1.y);
  const double w = std::abs(rect.p1.x - rect.p0.x), h = std::abs(rect.p1.y - rect.p0.y);
  cairo_rectangle(cr, x, y, w, h);
  SetSourceColor(cr, rect.fill);
  cairo_fill(cr);
  damage.mark(x, y, x + w, y + h, 1);
}

#if defined(__x86_64__)
/// std::fill(p, p + n, v) 64 bytes a store, aligned ones after the first (std::fill's loop, built
/// for the baseline x86-64, stores 16 bytes at a time: 0.16 ms of importance_sampling's frame,
/// 0.55-0.6 of that by these stores, in a test clearing half of a 1080p frame out of cache).
WARPREEL_AVX512 void FillAvx512(std::uint32_t* p, int n, std::uint32_t v) {
  const __m512i x = _mm512_set1_epi32(static_cast<int>(v));
  std::uint32_t* const end = p + n;
  if (n < 16) {
    if (n > 0) _mm512_mask_storeu_epi32(p, static_cast<__mmask16>((1u << n) - 1), x);
    return;
  }
  _mm512_storeu_si512(p, x);  // then from p's next 64-byte boundary, and the last 16 again
  p = reinterpret_cast<std::uint32_t*>((reinterpret_cast<std::uintptr_t>(p) + 64) &
                                       ~std::uintptr_t(63));
  for (; p + 16 <= end; p += 16) _mm512_store_si512(p, x);
  if (p < end) _mm512_storeu_si512(end - 16, x);
}
#endif

/// Sets every pixel of the tiles damage marks to its background.
void ClearTiles(Image& image, const Damage& damage) {
#if defined(__x86_64__)
  const bool avx512 = cpu::HasAvx512();
#endif
  for (int r = 0; r < damage.rows; ++r)
    damage.ForEachRun(r, r, [&](int c0, int c1) {
      const int x0 = c0 * Damage::kTileWidth, x1 = std::min(image.width, c1 * Damage::kTileWidth);
      const int y1 = std::min(image.height, (r + 1) * Damage::kTileHeight);
      for (int y = r * Damage::kTileHeight; y < y1; ++y) {
        auto* row =
            reinterpret_cast<std::uint32_t*>(image.pixels.data() + std::size_t(y) * image.stride);
#if defined(__x86_64__)
        if (avx512) {
          FillAvx512(row + x0, x1 - x0, damage.background);
          continue;
        }
#endif
        std::fill(row + x0, row + x1, damage.background);
      }
    });
}

}  // namespace

struct Rasterizer::Impl {
  Image image;
  SurfacePtr surface;
  ContextPtr cr;
  DotSprites sprites;
  StrokeMasks strokes;
  LineRaster lines;
  TextPainter text;
  /// The last frame was drawn to the end on last_background, so image.damage holds for it.
  bool last_complete = false;
  Rgba last_background;

  /// Reallocates the image and the Cairo objects over it when the frame size changes.
  void resize(int width, int height) {
    if (surface && image.width == width && image.height == height) return;
    if (width <= 0 || height <= 0 || width > kMaxSide || height > kMaxSide)
      throw std::invalid_argument(fmt::format("cannot rasterise a {}x{} frame", width, height));
    cr.reset();
    surface.reset();
    last_complete = false;
    image.width = width;
    image.height = height;
    image.stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, width);
    image.pixels = {};  // the old frame's pixels go before the new ones are taken
    const std::size_t bytes = std::size_t(image.stride) * height;
    image.pixels.reserve(bytes);
    (void)PopulatePages(image.pixels.data(), bytes);  // all written below, and painted every frame
    image.pixels.resize(bytes, 0);
    surface = SurfaceOver(image);
    cr.reset(cairo_create(surface.get()));
  }

  /// Resets the state a previous frame (or a failed one) may have left in the context, and the
  /// pixels to the background: only the tiles the last frame drew on, when it was drawn whole
  /// on the same background.
  void begin_frame(const Rgba& background) {
    if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) cr.reset(cairo_create(surface.get()));
    cairo_t* c = cr.get();
    cairo_identity_matrix(c);
    cairo_reset_clip(c);
    const bool partial = last_complete && image.damage.known && background == last_background;
    last_complete = false;
    if (partial) {
      cairo_surface_flush(surface.get());
      ClearTiles(image, image.damage);
      cairo_surface_mark_dirty(surface.get());
    } else {
      cairo_set_operator(c, CAIRO_OPERATOR_SOURCE);
      SetSourceColor(c, background);
      cairo_paint(c);
      cairo_surface_flush(surface.get());
      image.damage.background = image.pixel(0, 0);  // a solid paint: every pixel is the same
      last_background = background;
    }
    image.damage.reset(image.width, image.height, image.damage.background);
    cairo_set_operator(c, CAIRO_OPERATOR_OVER);
    cairo_set_antialias(c, CAIRO_ANTIALIAS_DEFAULT);
  }

  void draw(const DotBatch& batch) {
    // The blitter writes the pixels behind Cairo's back: hand them over and back.
    cairo_surface_flush(surface.get());
    BlitDots(batch, image, sprites);
    cairo_surface_mark_dirty(surface.get());
  }
  void draw(const Polyline& line) {
    // A fill by our own code (a shaded cell of a warped grid: a hundred of them move every frame,
    // and Cairo's scan conversion of each cost more than its pixels), by Cairo if too wide
    if (HasFill(line)) {
      cairo_surface_flush(surface.get());
      const bool filled = lines.fill(line, image);
      cairo_surface_mark_dirty(surface.get());
      if (!filled) {
        TracePolyline(cr.get(), line);
        SetSourceColor(cr.get(), line.fill);
        cairo_fill(cr.get());
        const auto [lo, hi] = BoundsOf(line);
        image.damage.mark(lo.x, lo.y, hi.x, hi.y, 1);  // antialiased edges
      }
    }
    if (!HasStroke(line)) return;  // the SVG writer skips the same lines
    // Which way a line is drawn depends on the line alone, never on the frames drawn before, so
    // the pixels do not depend on which thread drew what: a moving line by our own code, far
    // cheaper than Cairo's scan conversion; a still one through its cached Cairo mask, or by Cairo
    // straight onto the frame when it is too large for a mask
    cairo_surface_flush(surface.get());
    const bool done = line.still ? strokes.draw(line, image) : (lines.draw(line, image), true);
    cairo_surface_mark_dirty(surface.get());
    if (!done) DrawPolyline(cr.get(), line, image.damage);
  }
  void draw(const Rect& rect) { DrawRect(cr.get(), rect, image.damage); }
  void draw(const Text& t) {
    // Blended by our own code, as the dots are, unless Cairo draws it after all
    cairo_surface_flush(surface.get());
    const auto ink = text.draw(cr.get(), t, image);
    cairo_surface_mark_dirty(surface.get());
    if (ink) image.damage.mark(ink->x0, ink->y0, ink->x1, ink->y1, 2);  // antialiased glyph edges
  }
};

Rasterizer::Rasterizer(std::shared_ptr<SharedDotSprites> sprites)
    : impl_(std::make_unique<Impl>()) {
  impl_->sprites.share(std::move(sprites));
}
Rasterizer::~Rasterizer() = default;

void Rasterizer::prepare(int width, int height) {
  impl_->resize(width, height);
}

const Image& Rasterizer::draw(const DrawList& list) {
  impl_->resize(list.width, list.height);
  impl_->begin_frame(list.background);
  for (const DrawItem& item : list.items)
    std::visit([this](const auto& x) { impl_->draw(x); }, item);
  cairo_surface_flush(impl_->surface.get());
  if (cairo_status_t status = cairo_status(impl_->cr.get()); status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(
        fmt::format("Cairo failed to draw a frame: {}", cairo_status_to_string(status)));
  impl_->last_complete = true;
  impl_->strokes.end_frame();
  impl_->text.end_frame();
  return impl_->image;
}

void WritePng(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.stride != cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, image.width) ||
      image.pixels.size() < std::size_t(image.stride) * image.height)
    throw std::invalid_argument(fmt::format("cannot write {}: not an ARGB32 image", path));
  const std::string png = EncodePng(image);
  // Written under a temporary name and renamed, so a failed write never leaves a truncated
  // PNG under the real name.
  const std::string partial = path + ".part";
  std::FILE* file = std::fopen(partial.c_str(), "wb");
  bool written = file && std::fwrite(png.data(), 1, png.size(), file) == png.size();
  int saved = errno;
  if (file && std::fclose(file) != 0 && written) written = false, saved = errno;
  if (!written) {
    std::remove(partial.c_str());
    throw std::runtime_error(
        fmt::format("cannot write {}: {}", path, std::strerror(saved ? saved : EIO)));
  }
  std::error_code error;
  std::filesystem::rename(partial, path, error);
  if (error) {
    std::remove(partial.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: {}", path, error.message()));
  }
}

}  // namespace warpreel
