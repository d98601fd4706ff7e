#pragma once
// Text through Cairo with kFontFamily found by fontconfig and loaded with fixed rendering options
// (grey antialiasing, no hinting, unrounded metrics), so labels have the same pixels everywhere.
#include <cairo.h>

#include <optional>
#include <string>

#include "render/drawlist.h"
#include "render/formula_masks.h"

namespace warpreel {

/// Sets c, quantised to bytes as the dot blitter and the SVG writer quantise it, as cr's source.
void SetSourceColor(cairo_t* cr, const Rgba& c);

/// Sets cr's path to the line and its stroke to the line's width and dash (points finite, at
/// least two), with butt caps and mitred joins at SVG's miter limit 4.
void TracePolyline(cairo_t* cr, const Polyline& line);

/// Draws Text items, typeset ones too; resolves the regular and bold faces on first use.
class TextPainter {
 public:
  TextPainter() = default;
  ~TextPainter();
  TextPainter(const TextPainter&) = delete;
  TextPainter& operator=(const TextPainter&) = delete;
  /// The box of the glyphs' outlines, in the context's (pixel) coordinates.
  struct Ink {
    double x0, y0, x1, y1;
  };
  /// Draws text with its anchor point on the baseline at text.p and returns its ink (none when
  /// nothing is drawn). Throws UserError if fontconfig cannot find kFontFamily (another font
  /// would change every label's pixels).
  std::optional<Ink> draw(cairo_t* cr, const Text& text);
  /// The advance of utf8 (valid UTF-8) at size px, as draw places it.
  double advance(cairo_t* cr, const std::string& utf8, double size, bool bold);

 private:
  cairo_font_face_t* face(bool bold);
  void select(cairo_t* cr, double size, bool bold);
  std::optional<Ink> draw_typeset(cairo_t* cr, const Text& text);
  cairo_font_face_t* faces_[2] = {nullptr, nullptr};
  cairo_font_options_t* options_ = nullptr;
  FormulaMasks formulas_;
};

}  // namespace warpreel
