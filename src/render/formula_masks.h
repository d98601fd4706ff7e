#pragma once
// A typeset formula's coverage, filled once into an A8 mask per size and sub-pixel offset and
// composited in the label's colour after that: a label that holds still (as labels do) costs a
// mask blend per frame rather than the flattening and filling of every glyph's curves.
#include <cairo.h>

#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <vector>

#include "render/drawlist.h"
#include "render/raster.h"
#include "render/stroke_masks.h"

namespace warpreel {

class FormulaMasks {
 public:
  FormulaMasks() = default;
  FormulaMasks(const FormulaMasks&) = delete;
  FormulaMasks& operator=(const FormulaMasks&) = delete;
  /// The pixels the mask covers, as x0, y0, x1, y1.
  struct Box {
    double x0, y0, x1, y1;
  };
  /// Fills formula (of label) with its baseline's start at (x, y), scale px per em, in color;
  /// the same pixels whether its mask was made now or frames ago. None for an empty formula.
  /// With onto (the image cr draws on, flushed), the mask is blended by our own code, to the
  /// byte as Cairo composites it (pixman's "over" of a solid colour through an A8 mask).
  std::optional<Box> draw(cairo_t* cr, const std::shared_ptr<const TypesetLabel>& label,
                          const tex::Formula& formula, double x, double y, double scale,
                          const Rgba& color, Image* onto = nullptr);

 private:
  struct Mask {
    std::shared_ptr<const TypesetLabel> label;  ///< keeps the formula's address from reuse
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface{
        nullptr, cairo_surface_destroy};
    int x0 = 0, y0 = 0;  ///< the mask's top left from the pixel holding the formula's origin
    std::vector<CoverageRun> runs;  ///< of the surface's coverage
  };
  using Key = std::tuple<const tex::Formula*, double, double, double>;  // scale, offsets in px
  const Mask& mask(const std::shared_ptr<const TypesetLabel>& label, const tex::Formula& formula,
                   double scale, double fx, double fy);
  std::map<Key, Mask> masks_;
};

}  // namespace warpreel
