#pragma once
// A backend-independent list of what a frame shows, in pixel coordinates (origin top left).
// The Cairo raster and the SVG writer both consume it, so a video frame and its SVG agree.
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "math/vecmath.h"
#include "tex/path.h"

namespace warpreel {

/// Straight (not premultiplied) sRGB colour with alpha, each in [0, 1].
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// One anti-aliased disc.
struct Dot {
  Vec2f p;  ///< centre, px
  float radius = 2;
  Rgba color;
  friend bool operator==(const Dot&, const Dot&) = default;
};

/// Dots drawn in list order (the composer sorts them back to front).
struct DotBatch {
  std::vector<Dot> dots;
  float outline = 0;  ///< width of a dark rim around each dot, px (0 for none)
  Rgba outline_color{0, 0, 0, 0.6f};
  friend bool operator==(const DotBatch&, const DotBatch&) = default;
};

struct Polyline {
  std::vector<Vec2f> points;
  Rgba color;
  float width = 1;
  bool closed = false;
  float dash = 0;  ///< dash length in px, 0 for a solid line
  /// A hint that the same line (colour aside) is drawn in the next frames too, as a planar
  /// domain's outline is: the raster keeps its coverage and only blends it in again.
  bool still = false;
  /// The inside filled with this colour first (a closed shape: a warped grid's cell shaded by its
  /// density); alpha 0 fills nothing.
  Rgba fill{0, 0, 0, 0};
  friend bool operator==(const Polyline&, const Polyline&) = default;
};

/// True for a line the backends draw: two or more points, all finite, and a positive width.
inline bool HasStroke(const Polyline& line) {
  if (line.points.size() < 2 || !(line.width > 0)) return false;
  for (Vec2f p : line.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

/// The corners of the box around line's points (two or more, finite).
struct PointBounds {
  Vec2f lo, hi;
};
inline PointBounds BoundsOf(const Polyline& line) {
  PointBounds b{line.points[0], line.points[0]};
  for (Vec2f p : line.points) b.lo = glm::min(b.lo, p), b.hi = glm::max(b.hi, p);
  return b;
}

/// True for a shape the backends fill: three or more points, all finite, a visible fill.
inline bool HasFill(const Polyline& line) {
  if (line.points.size() < 3 || !(line.fill.a > 0)) return false;
  for (Vec2f p : line.points)
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  return true;
}

/// An axis-aligned filled rectangle (chart bars, panel backgrounds, histogram cells).
struct Rect {
  Vec2f p0, p1;
  Rgba fill;
  friend bool operator==(const Rect&, const Rect&) = default;
};

enum class TextAnchor { Left, Center, Right };

/// A label with TeX math, laid out once per scene: runs of the text font and formulas' outlines,
/// each placed in ems of the label's size from the start of its baseline.
struct TypesetLabel {
  struct Run {
    double x = 0;                           ///< ems from the label's start
    std::string utf8;                       ///< text drawn in kFontFamily, or
    const tex::Formula* formula = nullptr;  ///< outlines filled, scaled by kMathScale
  };
  std::vector<Run> runs;
  std::vector<tex::Formula> formulas;  ///< what the runs point to
  double advance = 0;                  ///< ems, the width centring and right-anchoring use
};

/// TeX's 10 pt ems are drawn this many text ems wide: Computer Modern's x-height is 0.43 em,
/// DejaVu Sans's 0.55, and formulas beside text read best a little below that ratio.
inline constexpr double kMathScale = 1.18;

/// A line of UTF-8 text; p is the anchor point on the baseline.
/// The smallest text size drawn, in px of a 1080-line frame, scaled with the frame like every
/// size: 11.1 px at 854×480, so that every text stays legible in a draft.
inline constexpr float kSmallText = 25;

struct Text {
  Vec2f p;
  std::string utf8;
  float size = 16;  ///< font size, px
  Rgba color{1, 1, 1, 1};
  TextAnchor anchor = TextAnchor::Left;
  bool bold = false;
  /// Set for a label with math (or a `\$`): drawn from its runs, utf8 then holding the source.
  std::shared_ptr<const TypesetLabel> typeset = nullptr;
  friend bool operator==(const Text&, const Text&) = default;
};

/// Where a typeset label's runs start: its anchor less its share of the advance.
inline double TypesetStart(const Text& text) {
  const double share = text.anchor == TextAnchor::Left     ? 0
                       : text.anchor == TextAnchor::Center ? 0.5
                                                           : 1;
  return text.p.x - share * text.typeset->advance * text.size;
}

using DrawItem = std::variant<DotBatch, Polyline, Rect, Text>;

struct DrawList {
  int width = 0, height = 0;
  Rgba background{0.07f, 0.08f, 0.10f, 1};
  std::vector<DrawItem> items;
};

/// The font every backend uses, resolved through fontconfig (fonts-dejavu-core).
inline constexpr const char* kFontFamily = "DejaVu Sans";

}  // namespace warpreel
