#pragma once
// Polylines drawn through coverage masks: Cairo strokes a line once into an 8-bit mask, and each
// frame that shows the same line again (a planar domain's outline holds still through a whole
// scene) only blends the mask in with the line's colour, as the dot blitter blends its sprites.
// The raster sends the lines marked still through here, cached or not, so their pixels do not
// depend on which frames a rasterizer drew before; a mask costs more than a stroke the first time
// (0.1 ms or so for a 700 px circle), so moving lines are drawn by the line raster instead
// (render/line_raster.h).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "render/drawlist.h"
#include "render/raster.h"

namespace warpreel {

/// Pixels [x0, x1) x [y0, y1).
struct PixelBox {
  int x0, y0, x1, y1;
  long pixels() const { return long(std::max(0, x1 - x0)) * std::max(0, y1 - y0); }
};

/// Where a line's stroke can reach in a width x height frame: its points' box grown by the
/// miter's reach (miter limit 4 x half the width) and a pixel for the antialiased edge, in whole
/// pixels, clipped to the frame. line.points not empty.
PixelBox StrokeReach(const Polyline& line, int width, int height);

/// Blends n pixels at d with colour argb (premultiplied ARGB32) at the coverage bytes cover, one
/// per pixel ("over", as OverByte; coverage 0 leaves a pixel exactly as it was), eight at a time
/// with AVX-512 where the CPU has it unless portable. end: the end of the image's pixels (the
/// AVX-512 loop reads, but never writes, up to 32 bytes past the run while they lie before it).
void BlendCoverage(std::uint8_t* d, const std::uint8_t* cover, int n, std::uint32_t argb,
                   const std::uint8_t* end, bool portable = false);

/// BlendCoverage of n pixels that all have the coverage byte coverage (a filled shape's inside):
/// the same pixels, with the coverage's products worked out once; one channel at a time (the
/// line raster's fills have their own vector loop, tested against this).
void BlendConstant(std::uint8_t* d, int n, std::uint8_t coverage, std::uint32_t argb);

/// A row's columns [x0, x1) of a coverage mask whose ends have coverage above zero.
struct CoverageRun {
  int y, x0, x1;
};
/// The runs of the width x height bytes at coverage (stride bytes a row), row by row, holding all
/// its coverage above zero: a run goes on across at most max_gap zeros (blending zero leaves a
/// pixel as it was, and a run costs a call: a glyph's strokes are a few pixels apart).
std::vector<CoverageRun> CoverageRuns(const std::uint8_t* coverage, int stride, int width,
                                      int height, int max_gap);
/// The max_gap of glyphs' and formulas' masks: gaps shorter than the blend's eight-pixel step.
inline constexpr int kRunGap = 7;
/// BlendCoverage of each run of the mask coverage (stride bytes a row) placed with its top left
/// at pixel (x0, y0) of image, the parts outside the image left out.
void BlendCoverageRuns(Image& image, const std::uint8_t* coverage, int stride,
                       const std::vector<CoverageRun>& runs, int x0, int y0, std::uint32_t argb);

class StrokeMasks {
 public:
  /// Lines whose box is larger than this many pixels are not masked (say so by returning false);
  /// their masks would cost more memory than their strokes cost time.
  static constexpr long kMaxPixels = 1 << 20;

  /// Draws line (HasStroke) over image and marks its damage; false when the line is too large
  /// for a mask (nothing drawn then). portable: blend without AVX-512 (the same pixels, for
  /// tests to compare).
  bool draw(const Polyline& line, Image& image, bool portable = false);
  /// Forgets the masks that neither this frame nor the one before used.
  void end_frame();

 private:
  struct Mask {
    std::uint64_t hash = 0;
    Polyline shape;  ///< the line whose coverage it holds (its colour plays no part)
    int x0 = 0, y0 = 0, width = 0, height = 0, stride = 0;
    std::vector<std::uint8_t> coverage;
    /// Of coverage above zero, no zero inside: an outline's box is mostly empty, and only
    /// these are blended (and their tiles touched)
    std::vector<CoverageRun> runs;
    /// In frame pixels, per row of damage tiles, the spans of runs: all that drawing it touches
    /// (a circle's corners and middle are not cleared and converted again after it)
    std::vector<PixelBox> touched;
    std::uint64_t used = 0;  ///< the frame that last drew it
  };
  const Mask* find_or_build(const Polyline& line, const PixelBox& box);
  /// m's runs as boxes in frame pixels, merged per row of damage tiles where they share a tile.
  static std::vector<PixelBox> Touched(const Mask& m);

  std::vector<Mask> masks_;
  std::uint64_t frame_ = 1;
};

}  // namespace warpreel
