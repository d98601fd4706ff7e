#pragma once
// Thin anti-aliased polylines drawn by our own code, for lines that move from frame to frame (a
// 3D domain's outline as the camera orbits, a warped grid during a move): Cairo's scan converter
// steps 15 sub-rows per pixel row over the whole height of a path, which made a frame's few
// guide lines cost 1.5-3.5 ms at 1080p, more than its 10k dots. Each pixel's coverage here is
// computed from its distance to the segments near it, on the rows and columns they cross only.
// Filled shapes (a warped grid's shaded cells, a hundred of them moving every frame) likewise:
// each pixel's coverage is the exact area of the shape inside it.
#include <cstdint>
#include <vector>

#include "render/drawlist.h"
#include "render/raster.h"

namespace warpreel {

/// Strokes polylines as Cairo would with butt caps (the ends are cut square), the union of the
/// segments' bands (a pixel near a joint is blended once, with the larger coverage; joints come
/// out rounded where Cairo mitres them, which for the gentle turns of guide lines is the same to
/// within a few levels), and dashes of line.dash on, line.dash off from the first point. Coverage
/// of a pixel is the overlap of its box with the band across the segment, the box filter of an
/// axis-aligned line, exact for horizontal and vertical lines. Blended "over" with the same
/// 8-bit arithmetic as the dots and the stroke masks.
class LineRaster {
 public:
  /// Draws line's stroke (HasStroke) onto image, marking the tiles it touches in image.damage.
  /// Pixels drawn are those of a fresh drawing whatever the raster drew before, and the same
  /// with portable (no vector instructions; for tests) as without.
  void draw(const Polyline& line, Image& image, bool portable = false);

  /// Fills line's inside (HasFill; the nonzero rule, closed whether line.closed or not) with
  /// line.fill onto image, each pixel's coverage the exact area of the shape inside it, marking
  /// the tiles inked in image.damage. False, with nothing drawn, for a shape wider than the
  /// raster takes (kMaxFillWidth): the caller fills it by other means. The same pixels with
  /// portable (no vector instructions; for tests) as without.
  bool fill(const Polyline& line, Image& image, bool portable = false);

  /// The widest shape fill() takes, px.
  static constexpr int kMaxFillWidth = 8192;
  /// The largest shape, in bytes of its box's pixels, whose pixels fill() fetches ahead.
  static constexpr std::size_t kFetchedFillBytes = 64 * 1024;

 private:
  /// One straight piece of a stroke; cap_start and cap_end cut the band square at its ends (a
  /// path's ends and dashes' ends), else the end is rounded to join its neighbour.
  struct Piece {
    Vec2f a, b;
    bool cap_start = false, cap_end = false;
  };
  void cover(const Piece& piece, float half_width, bool portable, const Image& image);
  /// Blends the frame's coverage in the tiles touched (portable: one run a row, without AVX-512)
  /// and clears it.
  void blend(std::uint32_t argb, Image& image, bool portable);
  void resize(const Image& image);
  /// Marks the tiles of row y's columns col0..col1 as touched by the current shape.
  void touch(int y, int col0, int col1);

  std::vector<Piece> pieces_;
  std::vector<float> area_;          ///< fill()'s accumulated signed areas, zero outside it
  std::vector<std::uint8_t> mask_;   ///< the frame's coverage, zero outside draw()
  std::vector<std::uint8_t> tiles_;  ///< Damage-sized tiles touched by the current line
  std::vector<int> touched_;         ///< their indices, in the order first touched
  int width_ = 0, height_ = 0, columns_ = 0;  ///< the frame, and its tiles per row
};

}  // namespace warpreel
