#pragma once
// Text through Cairo with kFontFamily found by fontconfig and loaded with fixed rendering options
// (grey antialiasing, no hinting, unrounded metrics), so labels have the same pixels everywhere.
#include <cairo.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/drawlist.h"
#include "render/formula_masks.h"
#include "render/raster.h"
#include "render/stroke_masks.h"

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
  /// draw onto a rasterizer's frame (cr draws on onto, flushed, and is marked dirty after): the
  /// same pixels, blended by our own code from the coverage of each glyph and formula, which
  /// Cairo renders when a frame draws the same text as the one before (labels hold still and
  /// fade) and the painter keeps while the frames after draw it in any colour: without Cairo's
  /// text-to-glyph work and per-glyph compositing every frame. Text seen the first time, and
  /// text whose coverage did not give Cairo's pixels when it was made, Cairo draws.
  std::optional<Ink> draw(cairo_t* cr, const Text& text, Image& onto);
  /// Forgets the glyph runs that neither this frame nor the one before drew.
  void end_frame();
  /// How many of the glyph runs kept are made and blended by our own code.
  std::size_t blended_runs() const;
  /// The advance of utf8 (valid UTF-8) at size px, as draw places it.
  double advance(cairo_t* cr, const std::string& utf8, double size, bool bold);

 private:
  cairo_font_face_t* face(bool bold);
  void select(cairo_t* cr, double size, bool bold);
  std::optional<Ink> draw(cairo_t* cr, const Text& text, Image* onto);
  /// Selects text's font on cr; where cairo_show_text is to start utf8 (its anchor applied),
  /// and its ink there.
  std::pair<double, Ink> place(cairo_t* cr, const Text& text, const std::string& utf8);
  std::optional<Ink> draw_typeset(cairo_t* cr, const Text& text, Image* onto);
  /// A run of plain text in a frame of frame_width x frame_height as Cairo composites it: each
  /// glyph's coverage over the pixels before it, one glyph after another, or through one mask of
  /// them all where Cairo takes that way (glyph boxes overlapping). Glyphs that share no pixel
  /// are in one layer, later layers over earlier ones, each in the box [x0, x0 + width) x
  /// [y0, y0 + height) of the frame.
  struct GlyphRun {
    std::string utf8;
    float x = 0, y = 0, size = 0;
    TextAnchor anchor = TextAnchor::Left;
    bool bold = false;
    int frame_width = 0, frame_height = 0;
    Ink ink{};
    bool made = false;  ///< its layers made (the second frame that drew it)
    /// Cairo draws it straight onto the frame: too large, or the layers did not give Cairo's
    /// pixels when they were made (checked on two colours)
    bool cairo = false;
    int x0 = 0, y0 = 0, width = 0, height = 0;
    struct Layer {
      std::vector<std::uint8_t> coverage;  ///< width bytes a row
      std::vector<CoverageRun> runs;
    };
    std::vector<Layer> layers;
    std::uint64_t used = 0;  ///< the frame that last drew it
  };
  /// Text's run for onto's frame (plain text), made now if the last frame drew it too; null
  /// where Cairo draws it.
  const GlyphRun* glyph_run(cairo_t* cr, const Text& text, const Image& onto);
  /// Makes run's layers (run's box set, not empty): false if they do not give Cairo's pixels.
  bool make_layers(GlyphRun& run, const std::string& utf8, double x);
  cairo_font_face_t* faces_[2] = {nullptr, nullptr};
  cairo_font_options_t* options_ = nullptr;
  FormulaMasks formulas_;
  std::vector<GlyphRun> runs_;
  std::uint64_t frame_ = 1;
};

}  // namespace warpreel
