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

/// What DrawWarpedGrid takes of its two stages whatever s and the camera: the points of its lines
/// and of its cells' edges in both stages' worlds, and its cells' relative densities. The same in
/// every frame between two stages without keyframes.
struct WarpedGrid {
  int resolution = 0;
  bool shade = false;
  std::vector<Vec3> lines_a, lines_b;        ///< line after line, u1 fixed then u2
  std::vector<Vec3> cells_a, cells_b;        ///< round each cell's edges, cell after cell
  std::vector<double> density_a, density_b;  ///< per cell, with shade
};
WarpedGrid PrepareWarpedGrid(const Stage& a, const WarpParams& pa, const Stage& b,
                             const WarpParams& pb, int resolution, bool shade);
/// DrawWarpedGrid from the grid of a and b prepared.
void DrawWarpedGrid(const WarpedGrid& grid, const Stage& a, const WarpParams& pa, const Stage& b,
                    const WarpParams& pb, double s, const Camera& camera, float px, DrawList& list);

}  // namespace warpreel
