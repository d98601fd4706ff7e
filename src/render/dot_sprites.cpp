#include "render/dot_sprites.h"

#include <algorithm>
#include <cassert>
#include <cmath>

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

/// The plane as bytes in the sprite's padded rows.
std::vector<std::uint8_t> ToBytes(const std::vector<double>& plane, int size, int pitch) {
  std::vector<std::uint8_t> bytes(std::size_t(pitch) * size, 0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double c = std::clamp(plane[y * size + x], 0.0, 1.0);
      bytes[std::size_t(y) * pitch + x] = static_cast<std::uint8_t>(std::lround(c * 255));
    }
  return bytes;
}

}  // namespace

DotSprite MakeDotSprite(int radius_q, int outline_q, int sx, int sy) {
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
  const double cx = sprite.reach + double(sx) / kDotSubpixels;
  const double cy = sprite.reach + double(sy) / kDotSubpixels;

  std::vector<double> plane(n * n, 0.0);
  AddDisc(cx, cy, r, n, 1, plane);
  sprite.fill = ToBytes(plane, n, sprite.pitch);
  if (outline_q > 0) {
    // An SVG stroke of width w on a circle of radius r covers r - w/2 < |x| < r + w/2.
    std::fill(plane.begin(), plane.end(), 0.0);
    AddDisc(cx, cy, r + half_rim, n, 1, plane);
    AddDisc(cx, cy, r - half_rim, n, -1, plane);
    sprite.ring = ToBytes(plane, n, sprite.pitch);
  }

  sprite.spans.resize(n);
  for (int y = 0; y < n; ++y) {
    int first = n, last = -1;
    for (int x = 0; x < n; ++x) {
      const std::size_t at = std::size_t(y) * sprite.pitch + x;
      if (sprite.fill[at] || (!sprite.ring.empty() && sprite.ring[at]))
        first = std::min(first, x), last = x;
    }
    if (last >= 0) sprite.spans[y] = {first / kDotChunk, last / kDotChunk + 1};
  }
  return sprite;
}

const DotSprite& DotSprites::get(int radius_q, int outline_q, int sx, int sy) {
  assert(radius_q > 0 && outline_q >= 0);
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
    bytes_ += sprite.fill.size() + sprite.ring.size() + sprite.spans.size() * sizeof(SpriteSpan);
  }
  return sprite;
}

}  // namespace warpreel
