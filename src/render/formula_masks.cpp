#include "render/formula_masks.h"

#include <algorithm>
#include <cmath>

#include "render/raster_color.h"
#include "render/raster_text.h"
#include "render/stroke_masks.h"

namespace warpreel {
namespace {

// Enough for every label of a scene at a few sizes; a moving label makes a mask per frame, so
// the masks are dropped together past this.
constexpr std::size_t kMaxMasks = 256;

/// Sets cr's path to one outline, each point at origin + scale * p.
void TraceOutline(cairo_t* cr, const tex::Path& path, double ox, double oy, double scale) {
  cairo_new_path(cr);
  std::size_t k = 0;
  const auto x = [&](std::size_t i) { return ox + scale * path.points[i].x; };
  const auto y = [&](std::size_t i) { return oy + scale * path.points[i].y; };
  for (tex::Path::Verb verb : path.verbs) {
    switch (verb) {
      case tex::Path::Verb::Move:
        cairo_move_to(cr, x(k), y(k));
        ++k;
        break;
      case tex::Path::Verb::Line:
        cairo_line_to(cr, x(k), y(k));
        ++k;
        break;
      case tex::Path::Verb::Cubic:
        cairo_curve_to(cr, x(k), y(k), x(k + 1), y(k + 1), x(k + 2), y(k + 2));
        k += 3;
        break;
      case tex::Path::Verb::Close:
        cairo_close_path(cr);
        break;
    }
  }
}

}  // namespace

const FormulaMasks::Mask& FormulaMasks::mask(const std::shared_ptr<const TypesetLabel>& label,
                                             const tex::Formula& formula, double scale, double fx,
                                             double fy) {
  const Key key{&formula, scale, fx, fy};
  if (const auto it = masks_.find(key); it != masks_.end()) return it->second;
  if (masks_.size() >= kMaxMasks) masks_.clear();
  // The control points' box holds the curves; a pixel more for the antialiased edge
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const tex::Path& path : formula.outlines)
    for (Vec2 p : path.points) {
      x0 = std::min(x0, fx + scale * p.x), x1 = std::max(x1, fx + scale * p.x);
      y0 = std::min(y0, fy + scale * p.y), y1 = std::max(y1, fy + scale * p.y);
    }
  Mask m;
  m.label = label;
  if (x0 <= x1 && std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) &&
      std::isfinite(y1)) {
    m.x0 = static_cast<int>(std::floor(x0)) - 1, m.y0 = static_cast<int>(std::floor(y0)) - 1;
    const int width = static_cast<int>(std::ceil(x1)) + 1 - m.x0;
    const int height = static_cast<int>(std::ceil(y1)) + 1 - m.y0;
    if (width > 0 && height > 0 && width <= 16384 && height <= 16384) {
      m.surface.reset(cairo_image_surface_create(CAIRO_FORMAT_A8, width, height));
      cairo_t* c = cairo_create(m.surface.get());
      cairo_set_fill_rule(c, CAIRO_FILL_RULE_WINDING);
      // Each outline filled on its own, as the SVG's <path>s are
      for (const tex::Path& path : formula.outlines) {
        TraceOutline(c, path, fx - m.x0, fy - m.y0, scale);
        cairo_fill(c);
      }
      cairo_destroy(c);
      cairo_surface_flush(m.surface.get());
      m.runs =
          CoverageRuns(cairo_image_surface_get_data(m.surface.get()),
                       cairo_image_surface_get_stride(m.surface.get()), width, height, kRunGap);
    }
  }
  return masks_.emplace(key, std::move(m)).first->second;
}

std::optional<FormulaMasks::Box> FormulaMasks::draw(
    cairo_t* cr, const std::shared_ptr<const TypesetLabel>& label, const tex::Formula& formula,
    double x, double y, double scale, const Rgba& color, Image* onto) {
  const double px = std::floor(x), py = std::floor(y);
  const Mask& m = mask(label, formula, scale, x - px, y - py);
  if (!m.surface) return std::nullopt;
  const double left = px + m.x0, top = py + m.y0;
  // (a place Cairo's own compositing is left to: too far out for an int)
  if (onto && std::abs(left) < 1e8 && std::abs(top) < 1e8) {
    BlendCoverageRuns(*onto, cairo_image_surface_get_data(m.surface.get()),
                      cairo_image_surface_get_stride(m.surface.get()), m.runs, int(left), int(top),
                      CairoSolidArgb(color));
  } else {
    SetSourceColor(cr, color);
    cairo_mask_surface(cr, m.surface.get(), left, top);
  }
  return Box{left, top, left + cairo_image_surface_get_width(m.surface.get()),
             top + cairo_image_surface_get_height(m.surface.get())};
}

}  // namespace warpreel
