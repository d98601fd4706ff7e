#pragma once
// The guides drawn under the points: each domain's outline (square, disk, hemisphere rim and
// silhouette, triangle, axes), the normal of a hemisphere, and Nori-style warped grid lines.
#include "render/camera.h"
#include "render/drawlist.h"
#include "scene/scene.h"

namespace warpreel {

/// Appends the outline of stage's domain, faded by alpha, line widths scaled by px (1 at 1080p).
void DrawDomainOutline(const Stage& stage, const WarpParams& params, const Camera& camera,
                       float alpha, float px, DrawList& list);

/// Lines of constant u1 and u2 (resolution of each) through stages a and b, interpolated by s.
/// With shade, each cell of the grid is filled with the colour of its density (at its centre,
/// relative to uniform, blended on the log scale between the stages), under the lines.
void DrawWarpedGrid(const Stage& a, const WarpParams& pa, const Stage& b, const WarpParams& pb,
                    double s, int resolution, const Camera& camera, float px, DrawList& list,
                    bool shade = false);

}  // namespace warpreel
