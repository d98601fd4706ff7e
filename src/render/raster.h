#pragma once
// Rasterises a DrawList into an ARGB32 image with Cairo (lines, text, rectangles) and a sprite
// blitter for dots (Cairo's arc+fill per dot is ten times too slow for 10k dots).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "pixels/damage.h"
#include "render/drawlist.h"

namespace warpreel {

/// An image in CAIRO_FORMAT_ARGB32 layout (premultiplied, native-endian 0xAARRGGBB).
struct Image {
  int width = 0, height = 0;
  int stride = 0;  ///< bytes per row
  std::vector<std::uint8_t> pixels;
  /// The ARGB32 word of pixel (x, y).
  std::uint32_t pixel(int x, int y) const {
    std::uint32_t v;
    std::memcpy(&v, pixels.data() + std::size_t(y) * stride + 4 * std::size_t(x), sizeof v);
    return v;
  }
  /// The tiles that may differ from the background (known only for a Rasterizer's frames).
  Damage damage;
};

/// Asks for the pixels [x0, x1) x [y0, y1) of image ahead of a blend into them: each row's first
/// and last pixel (a small shape's row is one or two cache lines; rows a frame's row apart are a
/// pattern no hardware prefetcher follows), or with whole_rows every cache line of each row (a
/// shape whose rows are longer than two lines but too short for the hardware's prefetch, as a
/// grid cell's). The box must lie inside the image.
inline void FetchRows(const Image& image, int x0, int x1, int y0, int y1, bool whole_rows = false) {
  if (x0 >= x1) return;
  const int step = whole_rows ? 16 : std::max(1, x1 - 1 - x0);  // 16 pixels: a cache line
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* row = image.pixels.data() + std::size_t(y) * image.stride;
    for (int x = x0; x < x1 - 1; x += step) __builtin_prefetch(row + 4 * x, 1);
    __builtin_prefetch(row + 4 * (x1 - 1), 1);
  }
}

class SharedDotSprites;

/// Draws DrawLists; keeps its Cairo surface and dot sprites between frames. One per thread.
class Rasterizer {
 public:
  /// sprites: dot sprites shared with the other rasterizers of a render (on other threads).
  explicit Rasterizer(std::shared_ptr<SharedDotSprites> sprites = nullptr);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;
  /// Draws list into the rasterizer's image (resized to list.width x list.height) and returns it.
  const Image& draw(const DrawList& list);
  /// Sizes the image for width x height frames ahead of the first one (its 8 MB at 1080p are
  /// touched once, page by page, at ~10 us a page on a VM whose host takes memory back).
  void prepare(int width, int height);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes an image as PNG (via Cairo) to path; throws std::runtime_error on failure.
void WritePng(const Image& image, const std::string& path);

}  // namespace warpreel
