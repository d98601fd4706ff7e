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

/// The same line but for its colour: the same coverage.
bool SameShape(const Polyline& a, const Polyline& b) {
  return a.points == b.points && a.width == b.width && a.closed == b.closed && a.dash == b.dash;
}

}  // namespace

PixelBox StrokeReach(const Polyline& line, int width, int height) {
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
  const PixelBox box = StrokeReach(line, image.width, image.height);
  if (box.pixels() > kMaxPixels) return false;
  const Mask* m = find_or_build(line, box);
  if (!m) return false;
  if (m->width <= 0 || m->height <= 0) return true;  // wholly outside the frame
  // The colour premultiplied, in the bytes' memory order (as the dot blitter packs it)
  const std::uint32_t argb = PremultipliedArgb(line.color);
  const std::uint8_t a = argb >> 24;
  if (a == 0) return true;
  std::uint8_t channel[4];
  std::memcpy(channel, &argb, 4);
  for (const Mask::Run& run : m->runs) {
    const std::uint8_t* cover = m->coverage.data() + std::size_t(run.y) * m->stride;
    std::uint8_t* row = image.pixels.data() + std::size_t(m->y0 + run.y) * image.stride + 4 * m->x0;
    for (int x = run.x0; x < run.x1; ++x) {
      const std::uint16_t c = cover[x];
      std::uint8_t* d = row + 4 * x;
      for (int k = 0; k < 4; ++k) d[k] = OverByte(d[k], c, channel[k], a);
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
