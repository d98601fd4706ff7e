#include "render/svg.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>

#include "render/dot_sprites.h"
#include "render/raster_color.h"
#include "render/svg_xml.h"

namespace warpreel {
namespace {

// Two decimals of a px are below the raster's 1/16 px quantisation of dots.
constexpr int kDecimals = 2;

/// Appends v with at most `decimals` decimals and no trailing zeros ("3", "12.5", "-0.25").
void AppendNumber(std::string& out, double v, int decimals = kDecimals) {
  const double scale = decimals == 2 ? 100.0 : 1000.0;
  // Clamped so the integer below cannot overflow; such points are far outside any frame.
  const long long q = std::llround(std::clamp(v, -1e12, 1e12) * scale);
  const long long whole = (q < 0 ? -q : q) / static_cast<long long>(scale);
  long long frac = (q < 0 ? -q : q) % static_cast<long long>(scale);
  if (q < 0) out += '-';
  char digits[24];
  out.append(digits, std::to_chars(digits, digits + sizeof digits, whole).ptr);
  if (frac == 0) return;
  int width = decimals;
  while (frac % 10 == 0) frac /= 10, --width;
  out += '.';
  char f[4] = {'0', '0', '0', '0'};
  for (int k = width - 1; k >= 0; --k, frac /= 10) f[k] = static_cast<char>('0' + frac % 10);
  out.append(f, width);
}

/// Appends name="#rrggbb", and name-opacity="a" only where the colour is translucent.
void AppendPaint(std::string& out, const char* name, const Rgba& c) {
  static constexpr char kHex[] = "0123456789abcdef";
  const int bytes[3] = {ColorByte(c.r), ColorByte(c.g), ColorByte(c.b)};
  out += ' ';
  out += name;
  out += "=\"#";
  for (int b : bytes) {
    out += kHex[b >> 4];
    out += kHex[b & 15];
  }
  out += '"';
  if (const int a = ColorByte(c.a); a < 255) {
    out += ' ';
    out += name;
    out += "-opacity=\"";
    AppendNumber(out, a / 255.0, 3);
    out += '"';
  }
}

/// Appends name="v".
void AppendAttribute(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  AppendNumber(out, v);
  out += '"';
}

bool Finite(Vec2f p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

/// Quantised as the raster quantises it, so "same colour" means the same bytes in both.
bool SameColor(const Rgba& a, const Rgba& b) {
  return ColorByte(a.r) == ColorByte(b.r) && ColorByte(a.g) == ColorByte(b.g) &&
         ColorByte(a.b) == ColorByte(b.b) && ColorByte(a.a) == ColorByte(b.a);
}

struct Writer {
  const DrawList& list;
  std::string& out;

  /// Whether the dot (with its rim) shows in the frame; the raster skips the others too.
  bool visible(const Dot& d, float half_rim) const {
    if (!(d.radius > 0) || !Finite(d.p)) return false;
    const float extent = d.radius + half_rim;
    return d.p.x + extent > 0 && d.p.x - extent < list.width && d.p.y + extent > 0 &&
           d.p.y - extent < list.height;
  }

  void circle(const Dot& d, bool with_fill) {
    out += "<circle";
    AppendAttribute(out, "cx", d.p.x);
    AppendAttribute(out, "cy", d.p.y);
    AppendAttribute(out, "r", std::min(d.radius, kMaxDotRadius));
    if (with_fill) AppendPaint(out, "fill", d.color);
    out += "/>\n";
  }

  void operator()(const DotBatch& batch) {
    const bool rim = batch.outline > 0 && ColorByte(batch.outline_color.a) > 0;
    const float half_rim = rim ? 0.5f * batch.outline : 0;
    // The rim is the stroke of every circle, so it is written once on the batch's group.
    if (rim) {
      out += "<g";
      AppendPaint(out, "stroke", batch.outline_color);
      AppendAttribute(out, "stroke-width", batch.outline);
      out += ">\n";
    }
    const std::vector<Dot>& dots = batch.dots;
    for (std::size_t i = 0; i < dots.size();) {
      if (!visible(dots[i], half_rim)) {
        ++i;
        continue;
      }
      // A run of visible dots of one colour shares the fill of a group.
      std::size_t end = i + 1;
      while (end < dots.size() && visible(dots[end], half_rim) &&
             SameColor(dots[end].color, dots[i].color))
        ++end;
      if (end - i == 1) {
        circle(dots[i], true);
      } else {
        out += "<g";
        AppendPaint(out, "fill", dots[i].color);
        out += ">\n";
        for (std::size_t k = i; k < end; ++k) circle(dots[k], false);
        out += "</g>\n";
      }
      i = end;
    }
    if (rim) out += "</g>\n";
  }

  void operator()(const Polyline& line) {
    auto points = [&] {
      for (std::size_t i = 0; i < line.points.size(); ++i) {
        if (i) out += ' ';
        AppendNumber(out, line.points[i].x);
        out += ',';
        AppendNumber(out, line.points[i].y);
      }
      out += '"';
    };
    if (HasFill(line)) {
      out += "<polygon points=\"";
      points();
      AppendPaint(out, "fill", line.fill);
      out += "/>\n";
    }
    if (!HasStroke(line)) return;
    out += line.closed ? "<polygon points=\"" : "<polyline points=\"";
    points();
    out += " fill=\"none\"";
    AppendPaint(out, "stroke", line.color);
    AppendAttribute(out, "stroke-width", line.width);
    if (line.dash > 0) AppendAttribute(out, "stroke-dasharray", line.dash);
    out += "/>\n";
  }

  void operator()(const Rect& rect) {
    if (!Finite(rect.p0) || !Finite(rect.p1)) return;
    out += "<rect";
    AppendAttribute(out, "x", std::min(rect.p0.x, rect.p1.x));
    AppendAttribute(out, "y", std::min(rect.p0.y, rect.p1.y));
    AppendAttribute(out, "width", std::abs(rect.p1.x - rect.p0.x));
    AppendAttribute(out, "height", std::abs(rect.p1.y - rect.p0.y));
    AppendPaint(out, "fill", rect.fill);
    out += "/>\n";
  }

  void operator()(const Text& text) {
    if (text.utf8.empty() || !(text.size > 0) || !std::isfinite(text.size) || !Finite(text.p))
      return;
    if (text.typeset) return typeset(text);
    out += "<text";
    AppendAttribute(out, "x", text.p.x);
    AppendAttribute(out, "y", text.p.y);
    AppendAttribute(out, "font-size", text.size);
    AppendPaint(out, "fill", text.color);
    if (text.anchor == TextAnchor::Center) out += " text-anchor=\"middle\"";
    if (text.anchor == TextAnchor::Right) out += " text-anchor=\"end\"";
    if (text.bold) out += " font-weight=\"bold\"";
    // Keeps runs of spaces as the raster draws them; browsers ignore it on an ancestor.
    out += " xml:space=\"preserve\">";
    AppendXmlEscaped(out, ValidUtf8(text.utf8));
    out += "</text>\n";
  }

  /// A label with math: its text runs as <text> at the raster's places, its formulas as one
  /// <path> per outline (filled on its own, as the raster fills it), all in one painted group.
  void typeset(const Text& text) {
    out += "<g";
    AppendPaint(out, "fill", text.color);
    if (text.bold) out += " font-weight=\"bold\"";
    out += ">\n";
    const double x0 = TypesetStart(text), scale = kMathScale * text.size;
    for (const TypesetLabel::Run& run : text.typeset->runs) {
      const double x = x0 + run.x * text.size;
      if (!run.formula) {
        out += "<text";
        AppendAttribute(out, "x", x);
        AppendAttribute(out, "y", text.p.y);
        AppendAttribute(out, "font-size", text.size);
        out += " xml:space=\"preserve\">";
        AppendXmlEscaped(out, run.utf8);
        out += "</text>\n";
        continue;
      }
      for (const tex::Path& path : run.formula->outlines) {
        out += "<path d=\"";
        std::size_t k = 0;
        const auto point = [&] {
          AppendNumber(out, x + scale * path.points[k].x);
          out += ' ';
          AppendNumber(out, text.p.y + scale * path.points[k].y);
          ++k;
        };
        for (tex::Path::Verb verb : path.verbs) {
          switch (verb) {
            case tex::Path::Verb::Move:
              out += 'M';
              point();
              break;
            case tex::Path::Verb::Line:
              out += 'L';
              point();
              break;
            case tex::Path::Verb::Cubic:
              out += 'C';
              point(), out += ' ', point(), out += ' ', point();
              break;
            case tex::Path::Verb::Close:
              out += 'Z';
              break;
          }
        }
        out += "\"/>\n";
      }
    }
    out += "</g>\n";
  }
};

/// Bytes to reserve up front, so writing never reallocates for a typical frame.
std::size_t EstimateSize(const DrawList& list) {
  std::size_t bytes = 512;
  for (const DrawItem& item : list.items) {
    bytes += 128;
    if (const auto* batch = std::get_if<DotBatch>(&item)) bytes += 64 * batch->dots.size();
    if (const auto* line = std::get_if<Polyline>(&item)) bytes += 16 * line->points.size();
  }
  return bytes;
}

}  // namespace

std::string ToSvg(const DrawList& list) {
  std::string out;
  out.reserve(EstimateSize(list));
  // The font is inherited by every <text>.
  fmt::format_to(std::back_inserter(out),
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" "
                 "viewBox=\"0 0 {0} {1}\" font-family=\"{2}\">\n",
                 list.width, list.height, kFontFamily);
  out += "<rect";
  AppendAttribute(out, "width", list.width);
  AppendAttribute(out, "height", list.height);
  AppendPaint(out, "fill", list.background);
  out += "/>\n";
  Writer writer{list, out};
  for (const DrawItem& item : list.items) std::visit(writer, item);
  out += "</svg>\n";
  return out;
}

}  // namespace warpreel
