#include "render/camera.h"

namespace warpreel {

Vec3 Camera::ViewDirection() const {
  double e = glm::radians(elevation_deg), a = glm::radians(azimuth_deg);
  // Straight above (or below), exactly: cos(pi/2) is 6e-17, which gave a planar stage seen from
  // above a depth of 6e-17 y, and so a full back-to-front sort by y on every frame
  const double horizontal = std::abs(elevation_deg) == 90 ? 0.0 : std::cos(e);
  return {horizontal * std::cos(a), horizontal * std::sin(a), std::sin(e)};
}

CameraFrame Camera::Frame() const {
  double a = glm::radians(azimuth_deg);
  Vec3 d = ViewDirection();
  Vec3 right(-std::sin(a), std::cos(a), 0);
  return {target, right, glm::cross(d, right), d, centre, pixels_per_unit};
}

Vec2 Camera::Project(const Vec3& p) const {
  return Frame().Project(p);
}

}  // namespace warpreel
