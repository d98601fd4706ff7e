#pragma once
// How a point travels from its place at one stage to the next, in the drawn world: straight
// (along the sphere between spherical stages), or rolled and pressed from the square onto the
// sphere, which is the uniform sphere's own proof.
#include <optional>
#include <span>

#include "scene/scene.h"

namespace warpreel {

/// A point's world position between stage a (s = 0) and stage b (s = 1): along the sphere
/// between two spherical stages (so it never cuts through the inside), straight otherwise.
inline Vec3 Morph(Domain a, const Vec3& wa, Domain b, const Vec3& wb, double s) {
  Vec3 p = wa + (wb - wa) * s;
  auto spherical = [](Domain d) { return d == Domain::Hemisphere || d == Domain::Sphere; };
  if (spherical(a) && spherical(b)) {
    double len = glm::length(p);
    if (len > 1e-6) return p / len;
  }
  return p;
}

/// The circular cylinder a rolling sheet lies on: its axis through point along unit direction
/// axis, and its radius.
struct Cylinder {
  Vec3 point, axis;
  double radius = 0;
};

/// What the roll and press takes of a point's place on its target whatever the move time: its
/// phi, the cosine and sine of it, and its distance from the z axis. Worked out once per target
/// stage rather than per frame.
struct RollTarget {
  double phi, cos_phi, sin_phi, radius;
};
RollTarget RollTargetOf(const Vec3& wb);

/// The roll-and-press move from the square, drawn as [-1, 1]^2 with u1 across and u2 up, onto a
/// hemisphere or sphere (Archimedes' hat box). The first half of the move rolls the sheet about
/// the direction of the uniform that does not become phi into the unit cylinder (for the
/// uniform sphere u2 -> phi, the sheet stretching to the circle's length, and u1 standing up as
/// the height z; GGX's phi comes from u1 instead), the second half presses the cylinder onto the
/// sphere along horizontal lines (each point keeps its phi; from radius 1 to its target's, and from
/// the cylinder's height to its target's z, which for the uniform warps is the same z: the area-
/// preserving projection). The halves meet at rest, as the cylinder. Ends exactly at the target's
/// positions.
class RollPress {
 public:
  /// For a target stage of this domain (hemisphere or sphere) whose phi comes from u_{phi_u}
  /// (1 or 2) and whose z grows with the other uniform (up = true, as uniform_hemisphere's with
  /// u1) or falls (uniform_sphere's z = 1 - 2 u1).
  RollPress(Domain target, int phi_u, bool up);
  /// The position of the point at wa on the square's world and wb on the target's at move time s.
  Vec3 operator()(const Vec3& wa, const Vec3& wb, double s) const;
  /// The same for many points at one move time, with targets[i] = RollTargetOf(wb[i]): what
  /// depends on s alone is worked out once, and the targets' angles are not worked out again.
  void operator()(std::span<const Vec3> wa, std::span<const Vec3> wb,
                  std::span<const RollTarget> targets, double s, std::span<Vec3> out) const;

  /// How far the roll has got at move time s (1 from s = 1/2), and the press (0 until 1/2).
  static double RollOf(double s);
  static double PressOf(double s);
  /// The cylinder the sheet lies on at roll a in (0, 1] (the unit cylinder about z at a = 1).
  Cylinder cylinder(double a) const;
  /// The cylinder's height for a point of the square at wa, before the press.
  double height(const Vec3& wa) const;

 private:
  /// The sheet at roll a: what every point's place on it takes of a.
  struct SheetAt {
    double a, width, kappa, centroid_depth;
    double cos_first, sin_first, cos_then, sin_then;  ///< Turn's two turns
  };
  SheetAt Curled(double a) const;
  Vec3 Roll(const SheetAt& sheet, const Vec3& wa, double phi) const;
  Vec3 Press(double press, const Vec3& wa, const Vec3& wb, const RollTarget& target) const;
  Vec3 Sheet(double h, double along, double out) const;
  Vec3 Turn(const Vec3& v, const SheetAt& sheet) const;
  double z_low_, z_high_;
  double up_;           ///< +1 or -1
  int across_;          ///< the world axis across the square that becomes phi (x 0, y 1)
  int height_axis_;     ///< the other, which becomes the height
  double normal_sign_;  ///< the sheet's normal (height x across) is normal_sign_ z
};

/// How the points of a panel travel into stage b from stage a, worked out once per frame. (The
/// loader allows the roll and press only from a square onto a hemisphere or sphere; elsewhere
/// the move is straight.)
class StageMove {
 public:
  StageMove(const Stage& b, const WarpParams& pb, Domain world_a, Domain world_b);
  Vec3 operator()(const Vec3& wa, const Vec3& wb, double s) const {
    return roll_ ? (*roll_)(wa, wb, s) : Morph(a_, wa, b_, wb, s);
  }
  /// True when the move is the roll and press, which takes RollTargets of its target's points.
  bool rolls() const { return roll_.has_value(); }
  /// The same for many points at one move time; targets as RollPress's, when the move rolls
  /// (without them, each point's are worked out).
  void operator()(std::span<const Vec3> wa, std::span<const Vec3> wb,
                  std::span<const RollTarget> targets, double s, std::span<Vec3> out) const;

 private:
  Domain a_, b_;
  std::optional<RollPress> roll_;
};

}  // namespace warpreel
