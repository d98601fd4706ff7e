#pragma once
// Composites dots into an ARGB32 image from cached coverage sprites with integer premultiplied
// "over": about a tenth of the cost of one Cairo arc fill per dot.
#include "render/dot_sprites.h"
#include "render/drawlist.h"
#include "render/raster.h"

namespace warpreel {

/// Draws the batch's dots in order over image: each dot's disc, then its rim on top (painted as
/// an SVG circle's fill and stroke are). Dots partly or wholly outside the image are clipped.
/// Marks the tiles it draws on in image.damage when that is known.
/// portable: skip the AVX2 blend (the same pixels, for tests to compare).
void BlitDots(const DotBatch& batch, Image& image, DotSprites& sprites, bool portable = false);

}  // namespace warpreel
