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
  return draw(cr, text, nullptr);
}

std::optional<TextPainter::Ink> TextPainter::draw(cairo_t* cr, const Text& text, Image& onto) {
  return draw(cr, text, &onto);
}

std::optional<TextPainter::Ink> TextPainter::draw(cairo_t* cr, const Text& text, Image* onto) {
  if (text.utf8.empty() || !(text.size > 0) || !std::isfinite(text.size) ||
      !std::isfinite(text.p.x) || !std::isfinite(text.p.y))
    return std::nullopt;
  if (text.typeset) return draw_typeset(cr, text, onto);
  if (onto)
    if (const GlyphRun* run = glyph_run(cr, text, *onto)) {
      const std::uint32_t argb = CairoSolidArgb(text.color);
      for (const GlyphRun::Layer& layer : run->layers)
        BlendCoverageRuns(*onto, layer.coverage.data(), run->width, layer.runs, run->x0, run->y0,
                          argb);
      return run->ink;
    }
  const std::string utf8 = ValidUtf8(text.utf8);
  const auto [x, ink] = place(cr, text, utf8);
  cairo_move_to(cr, x, text.p.y);
  SetSourceColor(cr, text.color);
  cairo_show_text(cr, utf8.c_str());
  return ink;
}

std::pair<double, TextPainter::Ink> TextPainter::place(cairo_t* cr, const Text& text,
                                                       const std::string& utf8) {
  select(cr, text.size, text.bold);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, utf8.c_str(), &extents);
  double x = text.p.x;
  // SVG's text-anchor aligns the advance width, not the ink extents.
  if (text.anchor != TextAnchor::Left)
    x -= (text.anchor == TextAnchor::Center ? 0.5 : 1.0) * extents.x_advance;
  const double left = x + extents.x_bearing, top = text.p.y + extents.y_bearing;
  return {x, Ink{left, top, left + extents.width, top + extents.height}};
}

namespace {

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

/// An image of width x height filled with the ARGB32 word ground.
Image Ground(int width, int height, std::uint32_t ground) {
  Image image{
      width, height, 4 * width, std::vector<std::uint8_t>(std::size_t(4) * width * height), {}};
  for (std::size_t i = 0; i < image.pixels.size(); i += 4)
    std::memcpy(&image.pixels[i], &ground, 4);
  return image;
}

/// v clamped to [0, limit] and cut to an int (a pixel's column or row).
int ClampedPixel(double v, int limit) {
  return static_cast<int>(std::clamp(v, 0.0, double(limit)));
}

}  // namespace

const TextPainter::GlyphRun* TextPainter::glyph_run(cairo_t* cr, const Text& text,
                                                    const Image& onto) {
  GlyphRun* found = nullptr;
  for (GlyphRun& run : runs_)
    if (run.x == text.p.x && run.y == text.p.y && run.size == text.size && run.bold == text.bold &&
        run.anchor == text.anchor && run.frame_width == onto.width &&
        run.frame_height == onto.height && run.utf8 == text.utf8) {
      found = &run;
      break;
    }
  if (!found) {
    // Seen once: Cairo draws it (text that changes every frame is never made into layers)
    GlyphRun run;
    run.utf8 = text.utf8;
    run.x = text.p.x, run.y = text.p.y, run.size = text.size;
    run.anchor = text.anchor, run.bold = text.bold;
    run.frame_width = onto.width, run.frame_height = onto.height;
    run.used = frame_;
    runs_.push_back(std::move(run));
    return nullptr;
  }
  GlyphRun& run = *found;
  run.used = frame_;
  if (run.made) return run.cairo ? nullptr : &run;
  run.made = true;
  const std::string utf8 = ValidUtf8(text.utf8);
  const auto [x, ink] = place(cr, text, utf8);
  run.ink = ink;
  // Cairo places each glyph's image at its origin rounded to a pixel and reaches a pixel past
  // the outlines for the antialiased edge: three pixels of margin hold all it draws
  constexpr double kMargin = 3;
  run.x0 = ClampedPixel(std::floor(run.ink.x0 - kMargin), onto.width);
  run.y0 = ClampedPixel(std::floor(run.ink.y0 - kMargin), onto.height);
  run.width = ClampedPixel(std::ceil(run.ink.x1 + kMargin), onto.width) - run.x0;
  run.height = ClampedPixel(std::ceil(run.ink.y1 + kMargin), onto.height) - run.y0;
  // Text that large costs its pixels either way
  constexpr long kMaxPixels = 1 << 20;
  if (!(ink.x1 > ink.x0 && ink.y1 > ink.y0) || run.width <= 0 || run.height <= 0)
    run.width = run.height = 0;  // nothing of it inked, or nothing in the frame
  else if (long(run.width) * run.height > kMaxPixels || !make_layers(run, utf8, x))
    run.cairo = true;
  return run.cairo ? nullptr : &run;
}

bool TextPainter::make_layers(GlyphRun& run, const std::string& utf8, double x) {
  const int w = run.width, h = run.height;
  SurfacePtr scratch(cairo_image_surface_create(CAIRO_FORMAT_A8, w, h), cairo_surface_destroy);
  ContextPtr c(cairo_create(scratch.get()), cairo_destroy);
  // An integer shift keeps every glyph's origin, and so its rounded pixel
  cairo_translate(c.get(), -run.x0, -run.y0);
  select(c.get(), run.size, run.bold);
  // The glyphs and their places exactly as cairo_show_text makes them, from the current point
  cairo_move_to(c.get(), x, run.y);
  double cx = 0, cy = 0;
  cairo_get_current_point(c.get(), &cx, &cy);
  cairo_glyph_t* glyphs = nullptr;
  int n = 0;
  if (cairo_scaled_font_text_to_glyphs(cairo_get_scaled_font(c.get()), cx, cy, utf8.c_str(), -1,
                                       &glyphs, &n, nullptr, nullptr,
                                       nullptr) != CAIRO_STATUS_SUCCESS)
    return false;
  const std::unique_ptr<cairo_glyph_t, decltype(&cairo_glyph_free)> own(glyphs, cairo_glyph_free);
  cairo_set_operator(c.get(), CAIRO_OPERATOR_ADD);
  cairo_set_source_rgba(c.get(), 0, 0, 0, 1);
  std::uint8_t* data = cairo_image_surface_get_data(scratch.get());
  const int stride = cairo_image_surface_get_stride(scratch.get());
  if (!data) return false;
  // Each glyph alone, as Cairo composites one: the coverage it leaves, taken from the scratch
  // (and cleared there) within its box and margin
  std::vector<std::uint8_t> depth(std::size_t(w) * h, 0), sum(std::size_t(w) * h, 0);
  struct Covered {
    int at;
    std::uint8_t coverage;
  };
  std::vector<Covered> covered;
  std::vector<std::vector<std::uint8_t>> layers;
  for (int i = 0; i < n; ++i) {
    cairo_text_extents_t e;
    cairo_glyph_extents(c.get(), &glyphs[i], 1, &e);
    if (!(e.width > 0 && e.height > 0)) continue;  // a space: Cairo composites nothing
    cairo_show_glyphs(c.get(), &glyphs[i], 1);
    cairo_surface_flush(scratch.get());
    const double gx = glyphs[i].x + e.x_bearing - run.x0, gy = glyphs[i].y + e.y_bearing - run.y0;
    const int x0 = ClampedPixel(std::floor(gx - 3), w);
    const int x1 = ClampedPixel(std::ceil(gx + e.width + 3), w);
    const int y0 = ClampedPixel(std::floor(gy - 3), h);
    const int y1 = ClampedPixel(std::ceil(gy + e.height + 3), h);
    covered.clear();
    std::uint8_t layer = 0;
    for (int y = y0; y < y1; ++y)
      for (int xx = x0; xx < x1; ++xx) {
        std::uint8_t& v = data[std::size_t(y) * stride + xx];
        if (v == 0) continue;
        const int at = y * w + xx;
        covered.push_back({at, v});
        layer = std::max(layer, depth[at]);
        v = 0;
      }
    cairo_surface_mark_dirty(scratch.get());
    if (covered.empty()) continue;
    if (layer >= 255) return false;
    if (layer >= layers.size()) layers.emplace_back(std::size_t(w) * h, 0);
    for (const Covered& p : covered) {
      layers[layer][p.at] = p.coverage;
      depth[p.at] = std::uint8_t(layer + 1);
      sum[p.at] = std::uint8_t(std::min(255, sum[p.at] + p.coverage));
    }
  }
  // Nothing may be left on the scratch: every pixel drawn belonged to a glyph's box
  for (int y = 0; y < h; ++y)
    for (int xx = 0; xx < w; ++xx)
      if (data[std::size_t(y) * stride + xx] != 0) return false;
  const auto as_layers = [&](std::vector<std::vector<std::uint8_t>> masks) {
    std::vector<GlyphRun::Layer> out;
    for (std::vector<std::uint8_t>& m : masks) {
      GlyphRun::Layer layer;
      layer.runs = CoverageRuns(m.data(), w, w, h, kRunGap);
      layer.coverage = std::move(m);
      out.push_back(std::move(layer));
    }
    return out;
  };
  // Cairo's pixels for two colours on two grounds, against the layers' (or where Cairo took its
  // one-mask way, the sum's)
  const auto gives_cairos = [&](const std::vector<GlyphRun::Layer>& candidate) {
    const std::pair<Rgba, std::uint32_t> tests[] = {{{0.95f, 0.35f, 0.55f, 0.6f}, 0xff406080u},
                                                    {{1, 1, 1, 1}, 0xff101418u}};
    for (const auto& [colour, ground] : tests) {
      Image theirs = Ground(w, h, ground), ours = Ground(w, h, ground);
      SurfacePtr surface(cairo_image_surface_create_for_data(theirs.pixels.data(),
                                                             CAIRO_FORMAT_ARGB32, w, h, 4 * w),
                         cairo_surface_destroy);
      ContextPtr t(cairo_create(surface.get()), cairo_destroy);
      cairo_translate(t.get(), -run.x0, -run.y0);
      select(t.get(), run.size, run.bold);
      cairo_move_to(t.get(), x, run.y);
      SetSourceColor(t.get(), colour);
      cairo_show_text(t.get(), utf8.c_str());
      cairo_surface_flush(surface.get());
      for (const GlyphRun::Layer& layer : candidate)
        BlendCoverageRuns(ours, layer.coverage.data(), w, layer.runs, 0, 0, CairoSolidArgb(colour));
      if (ours.pixels != theirs.pixels) return false;
    }
    return true;
  };
  run.layers = as_layers(std::move(layers));
  if (gives_cairos(run.layers)) return true;
  run.layers = as_layers({std::move(sum)});
  return gives_cairos(run.layers);
}

std::size_t TextPainter::blended_runs() const {
  return std::count_if(runs_.begin(), runs_.end(),
                       [](const GlyphRun& run) { return run.made && !run.cairo; });
}

void TextPainter::end_frame() {
  std::erase_if(runs_, [this](const GlyphRun& run) { return run.used + 1 < frame_; });
  ++frame_;
}

std::optional<TextPainter::Ink> TextPainter::draw_typeset(cairo_t* cr, const Text& text,
                                                          Image* onto) {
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
      if (const auto i = draw(cr, part, onto)) grow(*i);
      continue;
    }
    if (const auto box = formulas_.draw(cr, text.typeset, *run.formula, x, text.p.y,
                                        kMathScale * text.size, text.color, onto))
      grow({box->x0, box->y0, box->x1, box->y1});
  }
  return ink;
}

}  // namespace warpreel
