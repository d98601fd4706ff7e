#include "render/line_raster.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/raster_color.h"
#include "render/stroke_masks.h"

namespace warpreel {
namespace {

/// The length of [d - 1/2, d + 1/2] (a pixel's box across the band, its centre d from the
/// band's middle) inside [-h, h] (the band of half-width h).
inline float Overlap(float d, float h) {
  return std::max(0.0f, std::min(d + 0.5f, h) - std::max(d - 0.5f, -h));
}

}  // namespace

void LineRaster::cover(const Piece& piece, float hw) {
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
  for (int y = row0; y <= row1; ++y) {
    const float yc = y + 0.5f;
    // The columns of this row near the segment: its part within reach of the row, widened
    float x_lo, x_hi;
    if (short_piece) {
      x_lo = x_hi = 0;
    } else if (std::abs(dir.y) < 1e-6f) {
      x_lo = std::min(piece.a.x, piece.b.x), x_hi = std::max(piece.a.x, piece.b.x);
    } else {
      const float u0 = std::clamp((yc - reach - a.y) / dir.y, 0.0f, 1.0f);
      const float u1 = std::clamp((yc + reach - a.y) / dir.y, 0.0f, 1.0f);
      const float xa = a.x + u0 * dir.x, xb = a.x + u1 * dir.x;
      x_lo = std::min(xa, xb), x_hi = std::max(xa, xb);
    }
    const int col0 = short_piece ? box0 : std::max(0, static_cast<int>(std::floor(x_lo - reach)));
    const int col1 =
        short_piece ? box1 : std::min(width - 1, static_cast<int>(std::ceil(x_hi + reach)));
    if (col0 > col1) continue;
    std::uint8_t* row = mask_.data() + std::size_t(y) * width;
    const float vy = yc - a.y, s_row = vy * t.y, d_row = vy * n.y;
    for (int x = col0; x <= col1; ++x) {
      const float vx = x + 0.5f - a.x;
      const float s = vx * t.x + s_row, across = vx * n.x + d_row;
      const float past = std::min(s, 0.0f) * round_start + std::max(s - length, 0.0f) * round_end;
      const float d = std::sqrt(across * across + past * past);
      const float along =
          std::max(0.0f, std::min(1.0f, std::min(s + start_off, length - s + end_off)));
      const float coverage =
          std::max(0.0f, std::min(d + 0.5f, hw) - std::max(d - 0.5f, -hw)) * along;
      const auto c = static_cast<std::uint8_t>(static_cast<int>(coverage * 255.0f + 0.5f));
      row[x] = std::max(row[x], c);
    }
    // The tiles the row's columns lie in (a few may stay bare: blend skips those)
    const int tile_row = (y / Damage::kTileHeight) * columns_;
    for (int c = col0 / Damage::kTileWidth; c <= col1 / Damage::kTileWidth; ++c)
      if (!tiles_[tile_row + c]) tiles_[tile_row + c] = 1, touched_.push_back(tile_row + c);
  }
}

void LineRaster::blend(std::uint32_t argb, Image& image) {
  for (int tile : touched_) {
    tiles_[tile] = 0;
    const int x0 = (tile % columns_) * Damage::kTileWidth,
              y0 = (tile / columns_) * Damage::kTileHeight;
    const int x1 = std::min(width_, x0 + Damage::kTileWidth),
              y1 = std::min(height_, y0 + Damage::kTileHeight);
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
                    cover + first, last + 1 - first, argb);
      std::fill(cover + first, cover + last + 1, 0);
    }
    if (image.damage.known) image.damage.mark(x0, y0, x1, y1);
  }
  touched_.clear();
}

void LineRaster::draw(const Polyline& line, Image& image) {
  if (!HasStroke(line)) return;
  const std::uint32_t argb = PremultipliedArgb(line.color);
  if (argb >> 24 == 0) return;
  if (image.width != width_ || image.height != height_) {
    width_ = image.width, height_ = image.height;
    columns_ = (width_ + Damage::kTileWidth - 1) / Damage::kTileWidth;
    const int rows = (height_ + Damage::kTileHeight - 1) / Damage::kTileHeight;
    mask_.assign(std::size_t(width_) * height_, 0);
    tiles_.assign(std::size_t(columns_) * rows, 0);
  }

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
  for (const Piece& piece : pieces_) cover(piece, half_width);
  blend(argb, image);
}

}  // namespace warpreel
