#pragma once
// Which parts of a frame may differ from its background, in tiles of 32 x 8 pixels. The
// rasterizer records the tiles each item touches, so the next frame clears only those, and the
// YUV conversion converts only those and fills the rest with the background's code values: most
// of a frame is empty background (a 10k-dot disk covers a quarter of 1080p), and clearing and
// converting it was a third of a frame's work. Header-only, shared by render and encode.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "math/per_thread.h"

namespace warpreel {

struct Damage {
  // A multiple of the YUV conversion's 32-pixel vector step, and even rows for 4:2:0
  static constexpr int kTileWidth = 32, kTileHeight = 8;

  /// False: no claim, any pixel may be anything (a frame not drawn by the rasterizer).
  bool known = false;
  int width = 0, height = 0;     ///< of the frame, px
  int columns = 0, rows = 0;     ///< tiles
  std::uint32_t background = 0;  ///< the ARGB32 pixel every pixel of a clean tile holds
  /// rows x columns, row-major; 0 means every pixel of the tile is exactly background.
  std::vector<std::uint8_t> tiles;

  /// A frame of width x height, all background.
  void reset(int w, int h, std::uint32_t bg) {
    known = true;
    width = w, height = h, background = bg;
    columns = (w + kTileWidth - 1) / kTileWidth;
    rows = (h + kTileHeight - 1) / kTileHeight;
    tiles.assign(static_cast<std::size_t>(columns) * rows, 0);
  }

  /// Marks the tiles that meet the pixels [x0, x1) x [y0, y1) (clipped to the frame).
  void mark(int x0, int y0, int x1, int y1) {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, width), y1 = std::min(y1, height);
    if (x0 >= x1 || y0 >= y1) return;
    const int c0 = x0 / kTileWidth, c1 = (x1 - 1) / kTileWidth;
    for (int r = y0 / kTileHeight; r <= (y1 - 1) / kTileHeight; ++r)
      std::fill(tiles.begin() + r * columns + c0, tiles.begin() + r * columns + c1 + 1, 1);
  }

  /// Marks a box in pixel coordinates, grown by pad px and out to whole pixels; a box that is
  /// not finite marks everything (drawing it may have touched anything).
  void mark(double x0, double y0, double x1, double y1, double pad) {
    if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1))) {
      std::fill(tiles.begin(), tiles.end(), 1);
      return;
    }
    const auto clamp = [](double v) { return std::clamp(v, -1.0, 1e6); };
    mark(static_cast<int>(std::floor(clamp(x0 - pad))),
         static_cast<int>(std::floor(clamp(y0 - pad))),
         static_cast<int>(std::ceil(clamp(x1 + pad))),
         static_cast<int>(std::ceil(clamp(y1 + pad))));
  }

  bool dirty(int column, int row) const {
    return tiles[static_cast<std::size_t>(row) * columns + column] != 0;
  }

  /// Calls f(c0, c1) for each maximal run of tile columns [c0, c1) with a dirty tile in any of
  /// the tile rows top..bottom, left to right. (The rows are OR-ed into one row first, then that
  /// is scanned: testing every row for every column cost the YUV conversion 9%.)
  template <class F>
  void ForEachRun(int top, int bottom, F f) const {
    std::vector<std::uint8_t>& any = PerThread<std::vector<std::uint8_t>, struct AnyScratch>();
    const auto row = [&](int r) {
      return tiles.begin() + static_cast<std::ptrdiff_t>(r) * columns;
    };
    any.assign(row(top), row(top) + columns);
    for (int r = top + 1; r <= bottom; ++r)
      std::transform(any.begin(), any.end(), row(r), any.begin(),
                     [](std::uint8_t a, std::uint8_t b) { return std::uint8_t(a | b); });
    for (int c = 0; c < columns;) {
      if (!any[c]) {
        ++c;
        continue;
      }
      int end = c + 1;
      while (end < columns && any[end]) ++end;
      f(c, end);
      c = end;
    }
  }
};

}  // namespace warpreel
