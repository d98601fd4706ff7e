#pragma once
// The density a warp's map really produces, from its Jacobian, in the domain's own measure:
// 1/|det J| on planar and volume domains, 1/|dx/du1 x dx/du2| on the sphere, the hemisphere and
// the triangle (a surface in space). Exact where the warp gives its derivatives (built-in warps,
// by dual numbers); by central differences of sample() otherwise (a scene's own warps), with an
// error estimate, and with the points whose stencil straddles a branch of the map (the
// fold-over's diagonal) flagged rather than trusted.
#include <span>

#include "warps/warp.h"

namespace warpreel {

struct MapDensity {
  double density = 0;      ///< NaN where the map has no square Jacobian or the point is flagged
  double error = 0;        ///< estimated absolute error of density (0 when exact)
  bool exact = false;      ///< from the warp's own derivatives
  bool straddles = false;  ///< the differences cross a branch or a kink: density is not trusted
};

/// True when the map has a square Jacobian: 2 uniforms onto a plane or a surface, 3 onto a volume.
bool HasSquareJacobian(const Warp& warp);

/// The density of the map at u (u holds at least warp.dimension() values in [0, 1)).
MapDensity DensityFromMap(const Warp& warp, const WarpParams& params, std::span<const double> u);

}  // namespace warpreel
