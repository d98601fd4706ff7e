#pragma once
// Writes a DrawList as SVG directly (px units, one <circle> per dot): smaller and ~15x faster
// than Cairo's SVG surface, and drawn from the same list as the raster frame.
#include <string>

#include "render/drawlist.h"

namespace warpreel {

/// The whole SVG document for list.
std::string ToSvg(const DrawList& list);

}  // namespace warpreel
