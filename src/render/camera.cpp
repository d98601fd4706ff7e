#include "render/camera.h"

namespace warpreel {

Vec3 Camera::ViewDirection() const {
  double e = glm::radians(elevation_deg), a = glm::radians(azimuth_deg);
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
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

double Camera::Depth(const Vec3& p) const {
  return Frame().Depth(p);
}

}  // namespace warpreel
