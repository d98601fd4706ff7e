#pragma once
// An orthographic camera looking at the world's unit box from an elevation and azimuth.
// Planar stages are seen from straight above (x right, y up); 3D stages from a low elevation
// with a slow orbit; between them the camera eases along with the points.
#include "math/vecmath.h"

namespace warpreel {

/// A camera's axes, worked out once for many points (each costs a sincos or two).
struct CameraFrame {
  Vec3 target, right, up, toward_eye;
  Vec2 centre;
  double pixels_per_unit = 100;

  Vec2 Project(const Vec3& p) const {
    Vec3 q = p - target;
    return {centre.x + pixels_per_unit * glm::dot(q, right),
            centre.y - pixels_per_unit * glm::dot(q, up)};
  }
  double Depth(const Vec3& p) const { return glm::dot(p - target, toward_eye); }
};

struct Camera {
  double elevation_deg = 90, azimuth_deg = -90;
  Vec3 target{0, 0, 0};  ///< world point at the centre of the panel
  double pixels_per_unit = 100;
  Vec2 centre{0, 0};  ///< panel centre, px

  /// Screen position (px, y down) of a world point.
  Vec2 Project(const Vec3& p) const;
  /// The unit vector from the target towards the eye.
  Vec3 ViewDirection() const;
  /// The same projection for many points.
  CameraFrame Frame() const;
};

}  // namespace warpreel
