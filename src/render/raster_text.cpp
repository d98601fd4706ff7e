#include "render/raster_text.h"

#include <cairo-ft.h>
#include <fmt/format.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "math/error.h"
#include "render/raster_color.h"
#include "render/svg_xml.h"

namespace warpreel {
namespace {

struct PatternDeleter {
  void operator()(FcPattern* p) const { FcPatternDestroy(p); }
};
using PatternPtr = std::unique_ptr<FcPattern, PatternDeleter>;

bool HasFamily(const FcPattern* pattern, const char* family) {
  FcChar8* name = nullptr;
  for (int k = 0; FcPatternGetString(pattern, FC_FAMILY, k, &name) == FcResultMatch; ++k)
    if (std::strcmp(reinterpret_cast<const char*>(name), family) == 0) return true;
  return false;
}

/// The cairo face of kFontFamily's file for the weight, with rendering fixed in the pattern.
cairo_font_face_t* LoadFace(bool bold) {
  PatternPtr query(FcPatternCreate());
  FcPatternAddString(query.get(), FC_FAMILY, reinterpret_cast<const FcChar8*>(kFontFamily));
  FcPatternAddInteger(query.get(), FC_WEIGHT, bold ? FC_WEIGHT_BOLD : FC_WEIGHT_REGULAR);
  FcPatternAddInteger(query.get(), FC_SLANT, FC_SLANT_ROMAN);
  FcPatternAddInteger(query.get(), FC_WIDTH, FC_WIDTH_NORMAL);
  FcConfigSubstitute(nullptr, query.get(), FcMatchPattern);
  FcDefaultSubstitute(query.get());
  FcResult result = FcResultNoMatch;
  PatternPtr match(FcFontMatch(nullptr, query.get(), &result));
  FcChar8* file = nullptr;
  if (!match || !HasFamily(match.get(), kFontFamily) ||
      FcPatternGetString(match.get(), FC_FILE, 0, &file) != FcResultMatch)
    throw UserError(fmt::format(
        "font '{}' not found through fontconfig (install fonts-dejavu-core)", kFontFamily));
  int index = 0;
  FcPatternGetInteger(match.get(), FC_INDEX, 0, &index);

  // A pattern naming a file is used as is: the machine's fontconfig rules (hinting, subpixel
  // order, LCD filter) would otherwise change the glyphs' pixels from one machine to the next.
  PatternPtr face(FcPatternCreate());
  FcPatternAddString(face.get(), FC_FILE, file);
  FcPatternAddInteger(face.get(), FC_INDEX, index);
  FcPatternAddBool(face.get(), FC_ANTIALIAS, FcTrue);
  FcPatternAddBool(face.get(), FC_HINTING, FcFalse);
  FcPatternAddInteger(face.get(), FC_HINT_STYLE, FC_HINT_NONE);
  FcPatternAddBool(face.get(), FC_AUTOHINT, FcFalse);
  FcPatternAddInteger(face.get(), FC_RGBA, FC_RGBA_NONE);
  FcPatternAddBool(face.get(), FC_EMBEDDED_BITMAP, FcFalse);
  cairo_font_face_t* cairo_face = cairo_ft_font_face_create_for_pattern(face.get());
  if (cairo_font_face_status(cairo_face) != CAIRO_STATUS_SUCCESS)
    throw UserError(fmt::format("cannot load font {}: {}", reinterpret_cast<const char*>(file),
                                cairo_status_to_string(cairo_font_face_status(cairo_face))));
  return cairo_face;
}

}  // namespace

void SetSourceColor(cairo_t* cr, const Rgba& c) {
  // Cairo maps b / 255 back to exactly the byte b.
  cairo_set_source_rgba(cr, ColorByte(c.r) / 255.0, ColorByte(c.g) / 255.0, ColorByte(c.b) / 255.0,
                        ColorByte(c.a) / 255.0);
}

void TracePolyline(cairo_t* cr, const Polyline& line) {
  cairo_new_path(cr);
  cairo_move_to(cr, line.points[0].x, line.points[0].y);
  for (std::size_t i = 1; i < line.points.size(); ++i)
    cairo_line_to(cr, line.points[i].x, line.points[i].y);
  if (line.closed) cairo_close_path(cr);
  cairo_set_line_width(cr, line.width);
  const double dash = line.dash;
  cairo_set_dash(cr, &dash, line.dash > 0 ? 1 : 0, 0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  // SVG's default miter limit, so sharp corners of grid lines look the same in both.
  cairo_set_miter_limit(cr, 4);
}

TextPainter::~TextPainter() {
  for (cairo_font_face_t* f : faces_)
    if (f) cairo_font_face_destroy(f);
  if (options_) cairo_font_options_destroy(options_);
}

cairo_font_face_t* TextPainter::face(bool bold) {
  cairo_font_face_t*& f = faces_[bold ? 1 : 0];
  if (!f) f = LoadFace(bold);
  return f;
}

void TextPainter::select(cairo_t* cr, double size, bool bold) {
  if (!options_) {
    // Explicit, so neither the surface's nor the machine's defaults reach the pixels.
    options_ = cairo_font_options_create();
    cairo_font_options_set_antialias(options_, CAIRO_ANTIALIAS_GRAY);
    cairo_font_options_set_hint_style(options_, CAIRO_HINT_STYLE_NONE);
    cairo_font_options_set_hint_metrics(options_, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_subpixel_order(options_, CAIRO_SUBPIXEL_ORDER_DEFAULT);
  }
  cairo_set_font_face(cr, face(bold));
  cairo_set_font_size(cr, size);
  cairo_set_font_options(cr, options_);
}

double TextPainter::advance(cairo_t* cr, const std::string& utf8, double size, bool bold) {
  select(cr, size, bold);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, utf8.c_str(), &extents);
  return extents.x_advance;
}

std::optional<TextPainter::Ink> TextPainter::draw(cairo_t* cr, const Text& text) {
  if (text.utf8.empty() || !(text.size > 0) || !std::isfinite(text.size) ||
      !std::isfinite(text.p.x) || !std::isfinite(text.p.y))
    return std::nullopt;
  if (text.typeset) return draw_typeset(cr, text);
  const std::string utf8 = ValidUtf8(text.utf8);
  select(cr, text.size, text.bold);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, utf8.c_str(), &extents);
  double x = text.p.x;
  // SVG's text-anchor aligns the advance width, not the ink extents.
  if (text.anchor != TextAnchor::Left)
    x -= (text.anchor == TextAnchor::Center ? 0.5 : 1.0) * extents.x_advance;
  cairo_move_to(cr, x, text.p.y);
  SetSourceColor(cr, text.color);
  cairo_show_text(cr, utf8.c_str());
  const double left = x + extents.x_bearing, top = text.p.y + extents.y_bearing;
  return Ink{left, top, left + extents.width, top + extents.height};
}

std::optional<TextPainter::Ink> TextPainter::draw_typeset(cairo_t* cr, const Text& text) {
  const TypesetLabel& label = *text.typeset;
  const double x0 = TypesetStart(text);
  std::optional<Ink> ink;
  const auto grow = [&](const Ink& i) {
    ink = ink ? Ink{std::min(ink->x0, i.x0), std::min(ink->y0, i.y0), std::max(ink->x1, i.x1),
                    std::max(ink->y1, i.y1)}
              : i;
  };
  for (const TypesetLabel::Run& run : label.runs) {
    const double x = x0 + run.x * text.size;
    if (!run.formula) {
      Text part{Vec2f(static_cast<float>(x), text.p.y),
                run.utf8,
                text.size,
                text.color,
                TextAnchor::Left,
                text.bold,
                nullptr};
      if (const auto i = draw(cr, part)) grow(*i);
      continue;
    }
    if (const auto box = formulas_.draw(cr, text.typeset, *run.formula, x, text.p.y,
                                        kMathScale * text.size, text.color))
      grow({box->x0, box->y0, box->x1, box->y1});
  }
  return ink;
}

}  // namespace warpreel
