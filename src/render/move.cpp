#include "render/move.h"

#include <algorithm>
#include <cmath>

namespace warpreel {
namespace {

constexpr double kTurn = 2 * Pi<double>;

// sin(x)/x, and (1 - sin(x)/x), without the cancellation near 0
double Sinc(double x) {
  return std::abs(x) < 1e-4 ? 1 - x * x / 6 : std::sin(x) / x;
}
double OneMinusSinc(double x) {
  return std::abs(x) < 1e-3 ? x * x / 6 * (1 - x * x / 20) : 1 - std::sin(x) / x;
}

double Lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

// The sheet at roll a: its width (2, as drawn, to 2 pi, the unit circle's length) and curvature
// (the arc's angle grows as 2 pi a, closing the circle at a = 1)
double WidthAt(double a) {
  return Lerp(2.0, kTurn, a);
}
double CurvatureAt(double a) {
  return kTurn * a / WidthAt(a);
}
// How far the arc's centroid lies from its middle line, toward the centre of curvature: the sheet
// is kept centred on the origin as it curls (1, the radius, once it is the unit circle)
double CentroidDepth(double a) {
  double kappa = CurvatureAt(a);
  if (kappa == 0) return 0;
  return OneMinusSinc(kappa * WidthAt(a) / 2) / kappa;
}

// A turn about coordinate axis i (0 x, 1 y, 2 z), right-handed, by the angle of cosine c and
// sine s
Vec3 TurnAbout(int i, double c, double s, const Vec3& v) {
  int j = (i + 1) % 3, k = (i + 2) % 3;
  Vec3 r = v;
  r[j] = v[j] * c - v[k] * s;
  r[k] = v[j] * s + v[k] * c;
  return r;
}

}  // namespace

RollPress::RollPress(Domain target, int phi_u, bool up)
    : z_low_(target == Domain::Sphere ? -1.0 : 0.0),
      z_high_(1.0),
      up_(up ? 1.0 : -1.0),
      across_(phi_u == 2 ? 1 : 0),
      height_axis_(phi_u == 2 ? 0 : 1) {
  // The sheet's normal, its height direction crossed with its across direction: z when u2 runs
  // across (u1 x u2), -z when u1 does
  normal_sign_ = across_ == 1 ? 1.0 : -1.0;
}

RollTarget RollTargetOf(const Vec3& wb) {
  const double phi = std::atan2(wb.y, wb.x);
  return {phi, std::cos(phi), std::sin(phi), std::hypot(wb.x, wb.y)};
}

RollPress::SheetAt RollPress::Curled(double a) const {
  // The turn that stands the curled sheet up, by a of the way: first a quarter turn about its
  // across direction, which takes its height direction to the height (up z), then about z, which
  // takes its across direction to -y, the direction of growing phi where the sheet's middle line
  // lands (phi = pi), and its normal to x (up) or -x
  const double quarter = Pi<double> / 2;
  const double first = across_ == 1 ? -up_ * quarter * a : up_ * quarter * a;
  const double then = across_ == 1 ? 2 * quarter * a : -quarter * a;
  return {a,
          WidthAt(a),
          CurvatureAt(a),
          CentroidDepth(a),
          std::cos(first),
          std::sin(first),
          std::cos(then),
          std::sin(then)};
}

Vec3 RollPress::Turn(const Vec3& v, const SheetAt& sheet) const {
  const int first_axis = across_ == 1 ? 1 : 0;
  return TurnAbout(2, sheet.cos_then, sheet.sin_then,
                   TurnAbout(first_axis, sheet.cos_first, sheet.sin_first, v));
}

// The move's s is already eased at both ends: each half eases only where it meets the other, so
// the sheet comes to rest as the cylinder and sets off again from it, and the move's start and
// end are not slowed twice
double RollPress::RollOf(double s) {
  double x = std::clamp(2 * s, 0.0, 1.0);
  return 1 - (1 - x) * (1 - x);
}
double RollPress::PressOf(double s) {
  double x = std::clamp(2 * s - 1, 0.0, 1.0);
  return x * x;
}

double RollPress::height(const Vec3& wa) const {
  double h = (wa[height_axis_] + 1) / 2;  // the uniform that does not turn into phi
  return up_ > 0 ? Lerp(z_low_, z_high_, h) : Lerp(z_high_, z_low_, h);
}

// The sheet at roll a, written in the square's world axes: h along its height direction, the
// arc across it, and the curl out of its plane, toward the side it curls to (up for a target
// whose z grows with the height's uniform)
Vec3 RollPress::Sheet(double h, double along, double out) const {
  Vec3 v(0);
  v[height_axis_] = h;
  v[across_] = along;
  v.z = normal_sign_ * up_ * out;
  return v;
}

Cylinder RollPress::cylinder(double a) const {
  // The centre of curvature lies 1/kappa out of the sheet from its middle line
  const SheetAt sheet = Curled(a);
  Vec3 axis(0);
  axis[height_axis_] = 1;
  return {Turn(Sheet(0, 0, 1 / sheet.kappa - sheet.centroid_depth), sheet), Turn(axis, sheet),
          1 / sheet.kappa};
}

// phi is the target's, atan2(wb.y, wb.x)
Vec3 RollPress::Roll(const SheetAt& sheet, const Vec3& wa, double phi) const {
  // Across the sheet: from the point's place across the square to its target's phi, taken on the
  // sheet's side of the seam at phi = 0, so a point near it moves a little rather than round the
  // cylinder
  const double a = sheet.a, kappa = sheet.kappa;
  double t0 = (wa[across_] + 1) / 2;
  double t1 = phi / kTurn;
  if (t1 < 0) t1 += 1;
  t1 += std::round(t0 - t1);
  double w = sheet.width * (Lerp(t0, t1, a) - 0.5);  // arc length from the middle line
  double along = w * Sinc(kappa * w);                // sin(kappa w)/kappa
  double half = Sinc(kappa * w / 2);
  double depth = kappa * w * w / 2 * half * half;          // (1 - cos(kappa w))/kappa
  double h = Lerp(wa[height_axis_], up_ * height(wa), a);  // up z, once turned
  return Turn(Sheet(h, along, depth - sheet.centroid_depth), sheet);
}

Vec3 RollPress::Press(double press, const Vec3& wa, const Vec3& wb,
                      const RollTarget& target) const {
  // Along the horizontal line through the cylinder's point at the target's phi, inward to the
  // target's radius, and from the cylinder's height to the target's z (the same for uniform z)
  double r = Lerp(1.0, target.radius, press), z = Lerp(height(wa), wb.z, press);
  return {r * target.cos_phi, r * target.sin_phi, z};
}

Vec3 RollPress::operator()(const Vec3& wa, const Vec3& wb, double s) const {
  if (s <= 0) return wa;
  if (s >= 1) return wb;
  double press = PressOf(s);
  if (press <= 0) return Roll(Curled(RollOf(s)), wa, std::atan2(wb.y, wb.x));
  return Press(press, wa, wb, RollTargetOf(wb));
}

void RollPress::operator()(std::span<const Vec3> wa, std::span<const Vec3> wb,
                           std::span<const RollTarget> targets, double s,
                           std::span<Vec3> out) const {
  const std::size_t n = out.size();
  if (s <= 0 || s >= 1) {
    std::copy_n((s <= 0 ? wa : wb).begin(), n, out.begin());
    return;
  }
  double press = PressOf(s);
  if (press <= 0) {
    const SheetAt sheet = Curled(RollOf(s));
    for (std::size_t i = 0; i < n; ++i) out[i] = Roll(sheet, wa[i], targets[i].phi);
  } else {
    for (std::size_t i = 0; i < n; ++i) out[i] = Press(press, wa[i], wb[i], targets[i]);
  }
}

void StageMove::operator()(std::span<const Vec3> wa, std::span<const Vec3> wb,
                           std::span<const RollTarget> targets, double s,
                           std::span<Vec3> out) const {
  if (roll_ && targets.size() == out.size()) return (*roll_)(wa, wb, targets, s, out);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = (*this)(wa[i], wb[i], s);
}

StageMove::StageMove(const Stage& b, const WarpParams& pb, Domain world_a, Domain world_b)
    : a_(world_a), b_(world_b) {
  if (b.move != Move::RollPress || world_a != Domain::Square ||
      (world_b != Domain::Hemisphere && world_b != Domain::Sphere))
    return;
  // Which uniform turns into phi, and which way z runs with the other, from samples of the target
  auto at = [&](double u1, double u2) {
    double u[4] = {u1, u2, 0.5, 0.5};
    return b.warp->sample(std::span<const double>(u, 4), pb);
  };
  auto phi = [](const Vec3& w) { return std::atan2(w.y, w.x); };
  const Vec3 mid = at(0.3, 0.3);
  double by_u1 = std::abs(std::remainder(phi(at(0.4, 0.3)) - phi(mid), kTurn));
  double by_u2 = std::abs(std::remainder(phi(at(0.3, 0.4)) - phi(mid), kTurn));
  int phi_u = by_u2 >= by_u1 ? 2 : 1;
  bool up = (phi_u == 2 ? at(0.6, 0.3) : at(0.3, 0.6)).z >= mid.z;
  roll_.emplace(b.warp->domain(), phi_u, up);
}

}  // namespace warpreel
