#pragma once
// The outlines of a page of dvisvgm --no-fonts, read from the SVG subset it writes: glyph
// <path>s in <defs> placed by <use>, rules as <rect>, and transform= on any of them or their <g>.
#include <string_view>
#include <vector>

#include "tex/path.h"

namespace warpreel::tex {

/// Everything the page fills, one Path per element (SVG fills each on its own, so a rule
/// overlapping a glyph never cancels it under the nonzero rule), in its SVG user units (TeX's big
/// points) with y down. Numbers are read with std::from_chars, so the locale never changes a
/// coordinate. Throws UserError naming the construct for SVG outside that subset (an arc, an
/// unknown element holding geometry).
std::vector<Path> ParseDvisvgmPage(std::string_view svg);

/// Appends the outline of an SVG path's d= to out, each point mapped by m (a, b, c, d, e, f as in
/// SVG's matrix()). Throws UserError for a command outside M L H V C S Q T Z and their relative
/// forms.
void AppendPathData(std::string_view d, const double m[6], Path& out);

}  // namespace warpreel::tex
