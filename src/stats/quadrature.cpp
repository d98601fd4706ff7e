#include "stats/quadrature.h"

#include <algorithm>
#include <cmath>

#include <boost/math/quadrature/gauss_kronrod.hpp>

namespace warpreel {
namespace {

/// G3-K7: on cells this small a low order converges as fast as K15 at half the evaluations.
using GaussKronrod = boost::math::quadrature::gauss_kronrod<double, 7>;

/// An adaptive rule's bisection depth and relative tolerance (of Kronrod's error estimate, which
/// overstates the error of a smooth integrand by orders of magnitude).
struct Rule {
  unsigned depth;
  double tolerance;
};
/// A 2D cell needs a relative error well below 1/sqrt(its count); 3D nests three rules, so it
/// gets a looser one for its ~10x larger cells.
constexpr Rule kRule2D{15, 1e-6}, kRule3D{6, 1e-3};

/// How many times an edge cell is split into quarters while its two nesting orders disagree.
constexpr int kMaxSplits = 5;

/// Errors below this fraction of a sample are not worth chasing: far below any count's noise (a
/// cell expecting E samples is off by sqrt(E)), even summed over the pool.
constexpr double kFloor = 1e-3;
/// An inner rule's floor, relative to its outer rule's (per unit of the outer coordinate): its
/// errors are noise to the outer rule, which would bisect to its depth chasing them.
constexpr double kInnerFloor = 0.01;
/// The error allowed a cell expecting E samples: this fraction of its noise sqrt(E).
constexpr double kNoiseFraction = 1e-3;

/// The adaptive rule to the rule's relative tolerance or an absolute error of `floor`, whichever
/// is looser: the far tails of a Gaussian, or the sliver of a lobe beside the edge of its support,
/// need no relative precision, and chasing it costs the most. Over a whole cell, `unit` > 0 also
/// allows kNoiseFraction of the count's noise (the pole of a (phi, cos theta) grid is a square-root
/// singularity that converges slowly).
template <typename F>
double Integrate(const F& f, double a, double b, Rule rule, double floor, double unit = 0) {
  double error = 0;
  double coarse = GaussKronrod::integrate(f, a, b, 0, rule.tolerance, &error);
  double allowed = std::max({rule.tolerance * std::abs(coarse), floor,
                             kNoiseFraction * std::sqrt(std::abs(coarse) * unit)});
  if (error <= allowed || coarse == 0) return coarse;  // all nodes zero: so is the error
  // Boost's tolerance is relative to the first estimate, which is the coarse one again
  return GaussKronrod::integrate(f, a, b, rule.depth, allowed / std::abs(coarse));
}

/// The integral over [a, b] of f, a function that is smooth except where it switches between zero
/// and non-zero: the rim of a disk, a triangle's edge. A jump left to adaptive quadrature costs
/// ~15 evaluations per bit of precision, and its noise keeps an outer rule from converging, so
/// the switches are located by bisection between probes and each piece is integrated smooth.
/// Sets *edge when f is zero anywhere it looked.
template <typename F>
double IntegrateRow(const F& f, double a, double b, Rule rule, double floor, bool* edge) {
  // Probes at both ends and the midpoints of kSteps steps between, so a switch next to an end
  // is found too (a disk's rim clipping a corner of the cell)
  constexpr int kSteps = 8;
  const double step = (b - a) / kSteps;
  auto probe = [&](int i) { return i == 0 ? a : i > kSteps ? b : a + (i - 0.5) * step; };
  double total = 0, piece_start = a, last = a, f_last = f(a);
  bool piece_inside = f_last != 0;  // NaN counts as inside, and propagates
  auto finish_piece = [&](double end) {
    if (piece_inside && end > piece_start) total += Integrate(f, piece_start, end, rule, floor);
    piece_start = end;
  };
  for (int i = 1; i <= kSteps + 1; ++i) {
    double x = probe(i), f_x = f(x);
    if ((f_x != 0) != piece_inside) {
      double lo = last, hi = x;  // the switch lies between these
      // Where the density has faded below the floor (a Gaussian's underflow at |x| ~ 38) the
      // switch's place does not matter
      if (std::abs(piece_inside ? f_last : f_x) * step > floor) {
        while (hi - lo > 1e-10 * (b - a)) {
          double mid = (lo + hi) / 2;
          ((f(mid) != 0) == piece_inside ? lo : hi) = mid;
        }
      }
      finish_piece((lo + hi) / 2);
      piece_inside = !piece_inside;
    }
    last = x;
    f_last = f_x;
  }
  if (!piece_inside || piece_start != a) *edge = true;  // a switch, or zero throughout
  finish_piece(b);
  return total;
}

/// Rows along axis `inner`, integrated over the other axis of a 2D box.
template <typename F>
double Nested2D(const F& f, const Vec3& lo, const Vec3& hi, int inner, double unit, bool* edge) {
  const double floor = kFloor * unit;
  const int outer = 1 - inner;
  const double row_floor = kInnerFloor * floor / (hi[outer] - lo[outer]);
  auto row = [&](double t) {
    auto along = [&](double s) {
      Vec3 p(0.0);
      p[inner] = s;
      p[outer] = t;
      return f(p);
    };
    return IntegrateRow(along, lo[inner], hi[inner], kRule2D, row_floor, edge);
  };
  return Integrate(row, lo[outer], hi[outer], kRule2D, floor, unit);
}

/// A 2D box. Where the support's edge crosses it, a nested rule is exact only if its rows cross
/// the edge: rows parallel to it (the rim of a disk at its top, a triangle's apex) miss what lies
/// between the outer rule's nodes. So an edge cell is integrated in both orders, and split into
/// quarters where they disagree.
template <typename F>
double Integrate2D(const F& f, const Vec3& lo, const Vec3& hi, double unit, int splits) {
  // An edge that only grazes the cell between the outer nodes and its side (the rim of a disk at
  // its top) shows on the perimeter
  constexpr int kPerimeterSteps = 8;
  bool edge = false;
  for (int i = 0; i <= kPerimeterSteps && !edge; ++i) {
    double t = double(i) / kPerimeterSteps;
    Vec3 p = lo + t * (hi - lo);
    edge = f({p.x, lo.y, 0}) == 0 || f({p.x, hi.y, 0}) == 0 || f({lo.x, p.y, 0}) == 0 ||
           f({hi.x, p.y, 0}) == 0;
  }
  double along_x = Nested2D(f, lo, hi, 0, unit, &edge);
  if (!edge) return along_x;
  double along_y = Nested2D(f, lo, hi, 1, unit, &edge);
  // Agreement to 1% of the count's noise will do
  double noise = unit * std::sqrt(std::max(std::abs(along_x) / unit, 1.0));
  if (splits == 0 || std::abs(along_x - along_y) <= 0.01 * noise) return (along_x + along_y) / 2;
  Vec3 mid = (lo + hi) / 2.0;
  double total = 0;
  for (int quarter = 0; quarter < 4; ++quarter) {
    Vec3 a = lo, b = mid;
    if (quarter & 1) a.x = mid.x, b.x = hi.x;
    if (quarter & 2) a.y = mid.y, b.y = hi.y;
    total += Integrate2D(f, a, b, unit, splits - 1);
  }
  return total;
}

}  // namespace

double IntegrateBox(const std::function<double(const Vec3&)>& f, const Vec3& lo, const Vec3& hi,
                    int dims, double unit) {
  if (dims == 2) return Integrate2D(f, lo, hi, unit, kMaxSplits);
  const double floor = kFloor * unit;
  // The 3D domains (cube, R^3) have no edges inside the grid, so one nesting order serves
  const Vec3 width = hi - lo;
  const double plane_floor = kInnerFloor * floor / width.z;
  const double row_floor = kInnerFloor * plane_floor / width.y;
  bool edge = false;
  auto plane = [&](double s2) {
    auto row = [&](double s1) {
      auto along = [&](double s0) { return f({s0, s1, s2}); };
      return IntegrateRow(along, lo.x, hi.x, kRule3D, row_floor, &edge);
    };
    return Integrate(row, lo.y, hi.y, kRule3D, plane_floor);
  };
  return Integrate(plane, lo.z, hi.z, kRule3D, floor, unit);
}

}  // namespace warpreel
