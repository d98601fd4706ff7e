#include "render/stroke_masks.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>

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

std::uint64_t HashShape(const Polyline& line) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (Vec2f p : line.points) h = Mix(Mix(h, Bits(p.x)), Bits(p.y));
  return Mix(Mix(Mix(h, Bits(line.width)), Bits(line.dash)), line.closed ? 1 : 0);
}

/// Where a line's stroke can reach: its points' box grown by the miter's reach (miter limit 4 x
/// half the width) and a pixel for the antialiased edge, in whole pixels, clipped to the frame.
struct Box {
  int x0, y0, x1, y1;
  long pixels() const { return long(std::max(0, x1 - x0)) * std::max(0, y1 - y0); }
};

Box StrokeBox(const Polyline& line, int width, int height) {
  Vec2f lo = line.points[0], hi = lo;
  for (Vec2f p : line.points) lo = glm::min(lo, p), hi = glm::max(hi, p);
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

}  // namespace

const StrokeMasks::Mask* StrokeMasks::find_or_build(const Polyline& shape, std::uint64_t hash,
                                                    const Image& image) {
  const Box box = StrokeBox(shape, image.width, image.height);
  for (Mask& m : masks_)
    if (m.hash == hash && m.x0 == box.x0 && m.y0 == box.y0 && m.width == box.x1 - box.x0 &&
        m.height == box.y1 - box.y0 && m.shape == shape) {
      m.used = frame_;
      return &m;
    }
  Mask m;
  m.hash = hash;
  m.shape = shape;
  m.x0 = box.x0, m.y0 = box.y0, m.width = box.x1 - box.x0, m.height = box.y1 - box.y0;
  m.used = frame_;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_A8, m.width, m.height);
  cairo_t* cr = cairo_create(surface);
  // An integer shift keeps every point's place in its pixel: the coverage of a stroke made
  // straight onto the frame, as the context there is set up
  cairo_translate(cr, -m.x0, -m.y0);
  TracePolyline(cr, shape);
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
  for (int y = 0; y < m.height; ++y) {
    const std::uint8_t* row = m.coverage.data() + std::size_t(y) * m.stride;
    for (int x = 0; x < m.width;) {
      if (row[x] == 0) {
        ++x;
        continue;
      }
      const int x0 = x;
      while (x < m.width && row[x] != 0) ++x;
      m.runs.push_back({y, x0, x});
    }
  }
  masks_.push_back(std::move(m));
  return &masks_.back();
}

bool StrokeMasks::draw(const Polyline& line, Image& image) {
  if (line.points.size() < 2 || !(line.width > 0)) return true;
  for (Vec2f p : line.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return true;  // as the SVG writer skips it
  if (StrokeBox(line, image.width, image.height).pixels() > kMaxPixels) return false;
  Polyline shape = line;
  shape.color = {};
  const Mask* m = find_or_build(shape, HashShape(shape), image);
  if (!m) return false;
  if (m->width <= 0 || m->height <= 0) return true;  // wholly outside the frame
  // The colour premultiplied, in the bytes' memory order (as the dot blitter packs it)
  const std::uint32_t a = ColorByte(line.color.a);
  if (a == 0) return true;
  const auto premultiplied = [a](float v) { return Div255(std::uint16_t(ColorByte(v) * a)); };
  const std::uint32_t argb = (a << 24) | (premultiplied(line.color.r) << 16) |
                             (premultiplied(line.color.g) << 8) | premultiplied(line.color.b);
  std::uint8_t channel[4];
  std::memcpy(channel, &argb, 4);
  for (const Mask::Run& run : m->runs) {
    const std::uint8_t* cover = m->coverage.data() + std::size_t(run.y) * m->stride;
    std::uint8_t* row = image.pixels.data() + std::size_t(m->y0 + run.y) * image.stride + 4 * m->x0;
    for (int x = run.x0; x < run.x1; ++x) {
      const std::uint16_t c = cover[x];
      std::uint8_t* d = row + 4 * x;
      const std::uint16_t keep = 255 - Div255(c * a);
      for (int k = 0; k < 4; ++k)
        d[k] = static_cast<std::uint8_t>(Div255(c * channel[k]) + Div255(d[k] * keep));
    }
  }
  if (image.damage.known) image.damage.mark(m->x0, m->y0, m->x0 + m->width, m->y0 + m->height);
  return true;
}

void StrokeMasks::end_frame() {
  std::erase_if(masks_, [this](const Mask& m) { return m.used + 1 < frame_; });
  ++frame_;
}

}  // namespace warpreel
