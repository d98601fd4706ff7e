#pragma once
// Composites dots into an ARGB32 image from cached coverage sprites with integer premultiplied
// "over": about a tenth of the cost of one Cairo arc fill per dot.
#include <cstdint>
#include <vector>

#include "render/dot_sprites.h"
#include "render/drawlist.h"
#include "render/raster.h"

namespace warpreel {

/// Draws the batch's dots in order over image: each dot's disc, then its rim on top (painted as
/// an SVG circle's fill and stroke are). Dots partly or wholly outside the image are clipped.
/// Marks the tiles it draws on in image.damage when that is known.
/// path: the fastest code this CPU runs (AVX-512 for dots wholly inside the image, AVX2 for the
/// rest), or for tests to compare, as it would run without AVX-512 or the portable loops: the
/// same pixels every way.
enum class BlitPath { Fastest, Avx2, Portable };
void BlitDots(const DotBatch& batch, Image& image, DotSprites& sprites,
              BlitPath path = BlitPath::Fastest);

/// PremultipliedArgb of each dot's colour into argb (resized to dots.size()): the blitter's first
/// step, several dots at a time on the fastest path, the same words every path.
void ArgbOfDots(const std::vector<Dot>& dots, std::vector<std::uint32_t>& argb,
                BlitPath path = BlitPath::Fastest);

}  // namespace warpreel
