#pragma once
// The cell grid of the chi-square test: each domain laid onto the unit square (or cube) of grid
// coordinates s, so that cells are boxes in s and the pdf can be integrated over each of them.
//
// A domain point x has axis coordinates c (a chart) and each axis maps c to s in [0, 1]:
//   square, cube, disk:  c = x, linear over the bounding box;
//   hemisphere, sphere:  c = (phi, cos theta), linear, so cells have equal solid angle (Mitsuba 3);
//   triangle:            c = (a, b) in an orthonormal frame of the triangle's plane, linear over
//                        the bounding rectangle of p, q, r;
//   strip, plane, space: c = x, and each unbounded axis through s = 1/2 + atan(c)/pi (or
//                        s = 2 atan(c)/pi on the strip's half line), a bijection onto (0, 1).
// Every chart has unit Jacobian in its domain's measure (d omega = d phi d cos theta), so the
// density in s is pdf(x) times the product of the axes' dc/ds.
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "math/vecmath.h"
#include "warps/warp.h"

namespace warpreel {

/// One axis of the grid: how its coordinate c maps onto s in [0, 1].
struct GridAxis {
  enum class Scale {
    Linear,    ///< s = (c - lo) / (hi - lo)
    Atan,      ///< c in R: s = 1/2 + atan(c)/pi
    HalfAtan,  ///< c in [0, inf): s = 2 atan(c)/pi
  };
  Scale scale = Scale::Linear;
  double lo = 0, hi = 1;  ///< the range of c for a Linear axis
  std::string_view name;  ///< what c is: "x", "phi", "cos theta", "a" ...

  /// s of an axis coordinate c (outside [0, 1] when c is outside a Linear axis' range).
  double ToGrid(double c) const;
  /// c of a grid coordinate s, and dc/ds.
  double FromGrid(double s, double* dc_ds) const;
};

/// The chart from a domain to axis coordinates.
enum class Chart {
  Cartesian,  ///< c = x
  Spherical,  ///< c = (phi in [0, 2 pi), cos theta)
  Plane,      ///< c = (a, b), the coordinates of x in the triangle's plane frame
};

/// How a warp's domain is laid onto the grid.
struct GridMap {
  Chart chart = Chart::Cartesian;
  int dims = 2;  ///< 2, or 3 for cube and space
  std::array<GridAxis, 3> axes;
  Vec3 origin{0.0}, e1{1, 0, 0}, e2{0, 1, 0}, normal{0, 0, 1};  ///< Plane chart's frame

  /// Axis coordinates of a domain point.
  Vec3 ToAxes(const Vec3& x) const;
  /// The domain point of axis coordinates.
  Vec3 FromAxes(const Vec3& c) const;
  /// Grid coordinates of a domain point; a coordinate outside [0, 1] means outside the grid.
  Vec3 ToGrid(const Vec3& x) const;
  /// The domain point at grid coordinates s, and |dx/ds| in the domain's measure.
  Vec3 FromGrid(const Vec3& s, double* jacobian) const;
};

/// The grid of a domain; triangles read p, q, r from params.
GridMap MakeGridMap(Domain domain, const WarpParams& params);

/// Observed and expected counts per cell, for the test and for drawing them side by side
/// (`warpreel stage --histogram`, as Nori's warptest does).
struct Histogram {
  GridMap map;
  std::array<int, 3> resolution{1, 1, 1};  ///< cells along s0, s1, s2 (1 along s2 in 2D)
  std::vector<double> observed;            ///< sample counts, cell i + nx (j + ny k)
  std::vector<double> expected;            ///< integrated pdf times the sample count, same order

  int size() const { return resolution[0] * resolution[1] * resolution[2]; }
  int Index(int i, int j, int k = 0) const { return i + resolution[0] * (j + resolution[1] * k); }
  /// The cell holding domain point x, or -1 when x is outside the grid. Points on the far edge
  /// (s = 1, as at the pole) count in the last cell.
  int CellOf(const Vec3& x) const;
  /// The cell's range in axis coordinates, e.g. "phi in [0.06, 0.12], cos theta in [0.98, 1]".
  std::string DescribeCell(int cell) const;
};

/// Cells per axis for a domain at a 2D resolution n (odd, so that a sharp boundary such as the
/// horizon lies inside a cell, not on an edge): spheres (2n+1) x n in (phi, cos theta), other
/// planar domains n x n, cube and space an odd n/5 per axis.
std::array<int, 3> GridResolution(Domain domain, int n);

/// A histogram with zero observed counts and the expected count of each cell for `samples`
/// samples: samples times the pdf integrated over the cell (stats/quadrature.h), to within ~1%
/// of each count's noise sqrt(E) and far less where the pdf is smooth.
Histogram ExpectedHistogram(const Warp& warp, const WarpParams& params, int n, double samples);

/// Counts points (a stage's samples) into h.observed; returns how many fell outside the grid.
int AddObserved(Histogram& h, std::span<const Vec3> points);

}  // namespace warpreel
