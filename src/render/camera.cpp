#include "render/camera.h"

namespace warpreel {

Vec3 Camera::ViewDirection() const {
  double e = glm::radians(elevation_deg), a = glm::radians(azimuth_deg);
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

Vec2 Camera::Project(const Vec3& p) const {
  double a = glm::radians(azimuth_deg);
  Vec3 d = ViewDirection();
  Vec3 right(-std::sin(a), std::cos(a), 0);
  Vec3 up = glm::cross(d, right);
  Vec3 q = p - target;
  return {centre.x + pixels_per_unit * glm::dot(q, right), centre.y - pixels_per_unit * glm::dot(q, up)};
}

double Camera::Depth(const Vec3& p) const { return glm::dot(p - target, ViewDirection()); }

}  // namespace warpreel
