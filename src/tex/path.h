#pragma once
// Filled outlines as TeX and dvisvgm give them: closed contours of lines and cubic Béziers, filled
// with the nonzero rule (as SVG fills a glyph's path).
#include <cstdint>
#include <vector>

#include "math/vecmath.h"

namespace warpreel::tex {

/// Contours of moves, lines and cubics; y points down, as in SVG and in a frame.
struct Path {
  enum class Verb : std::uint8_t { Move, Line, Cubic, Close };
  std::vector<Verb> verbs;
  std::vector<Vec2> points;  ///< one per Move and Line, three per Cubic (c1, c2, end)

  void move_to(Vec2 p) { verbs.push_back(Verb::Move), points.push_back(p); }
  void line_to(Vec2 p) { verbs.push_back(Verb::Line), points.push_back(p); }
  void cubic_to(Vec2 c1, Vec2 c2, Vec2 p) {
    verbs.push_back(Verb::Cubic);
    points.insert(points.end(), {c1, c2, p});
  }
  void close() { verbs.push_back(Verb::Close); }
  bool empty() const { return verbs.empty(); }
  friend bool operator==(const Path&, const Path&) = default;
};

/// One formula as TeX set it, in ems of its 10 pt text font: the origin is the left end of the
/// baseline, the advance is TeX's box width, height and depth its box above and below.
struct Formula {
  std::vector<Path> outlines;  ///< filled one after another, each with the nonzero rule
  double advance = 0, height = 0, depth = 0;
  friend bool operator==(const Formula&, const Formula&) = default;
};

}  // namespace warpreel::tex
