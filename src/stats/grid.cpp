#include "stats/grid.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "stats/quadrature.h"
#include "warps/triangle.h"

namespace warpreel {
namespace {

/// Grid coordinates this far outside [0, 1] still count in the edge cell: round-off of points on
/// a boundary (a triangle's edge in its plane frame, the pole at s = 1).
constexpr double kEdgeSlack = 1e-9;

GridAxis LinearAxis(std::string_view name, double lo, double hi) {
  return {GridAxis::Scale::Linear, lo, hi, name};
}
GridAxis UnboundedAxis(std::string_view name, GridAxis::Scale scale) {
  return {scale, 0, 0, name};
}

/// The triangle's plane frame: e1 along an edge onto which the opposite vertex projects inside,
/// so the bounding rectangle holds the triangle at half its area, even a skinny one. The edge
/// p -> q when r projects inside it (the histogram then shows the triangle as a scene draws it,
/// p bottom left), else the longest edge, onto which the opposite vertex always projects inside.
void SetTriangleFrame(const WarpParams& params, GridMap& map) {
  const std::array<Vec3, 3> v = TriangleVertices(params);
  int longest = 0;
  for (int i = 1; i < 3; ++i)
    if (glm::length(v[(i + 1) % 3] - v[i]) > glm::length(v[(longest + 1) % 3] - v[longest]))
      longest = i;
  Vec3 pq = v[1] - v[0];
  double t = glm::dot(v[2] - v[0], pq) / glm::dot(pq, pq);
  if (t >= 0 && t <= 1) longest = 0;
  const Vec3& a = v[longest];
  const Vec3& b = v[(longest + 1) % 3];
  const Vec3& c = v[(longest + 2) % 3];
  map.origin = a;
  map.e1 = glm::normalize(b - a);
  map.normal = glm::normalize(glm::cross(b - a, c - a));
  map.e2 = glm::cross(map.normal, map.e1);
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const Vec3& vertex : v) {
    Vec3 coords = map.ToAxes(vertex);
    lo = glm::min(lo, coords);
    hi = glm::max(hi, coords);
  }
  map.axes = {LinearAxis("a", lo.x, hi.x), LinearAxis("b", lo.y, hi.y), GridAxis{}};
}

std::string DescribeRange(const GridAxis& axis, double s_lo, double s_hi) {
  auto at = [&](double s) {
    double unused;
    if (axis.scale != GridAxis::Scale::Linear && s >= 1) return std::string("inf");
    if (axis.scale == GridAxis::Scale::Atan && s <= 0) return std::string("-inf");
    return fmt::format("{:.4g}", axis.FromGrid(s, &unused));
  };
  return fmt::format("{} in [{}, {}]", axis.name, at(s_lo), at(s_hi));
}

}  // namespace

double GridAxis::ToGrid(double c) const {
  switch (scale) {
    case Scale::Linear:
      return (c - lo) / (hi - lo);
    case Scale::Atan:
      return 0.5 + std::atan(c) * InvPi<double>;
    case Scale::HalfAtan:
      return 2 * std::atan(c) * InvPi<double>;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double GridAxis::FromGrid(double s, double* dc_ds) const {
  switch (scale) {
    case Scale::Linear:
      *dc_ds = hi - lo;
      return lo + s * (hi - lo);
    case Scale::Atan: {
      double c = std::tan(Pi<double> * (s - 0.5));
      *dc_ds = Pi<double> * (1 + c * c);
      return c;
    }
    case Scale::HalfAtan: {
      double c = std::tan(Pi<double> / 2 * s);
      *dc_ds = Pi<double> / 2 * (1 + c * c);
      return c;
    }
  }
  *dc_ds = std::numeric_limits<double>::quiet_NaN();
  return *dc_ds;
}

Vec3 GridMap::ToAxes(const Vec3& x) const {
  switch (chart) {
    case Chart::Cartesian:
      return x;
    case Chart::Spherical:
      return {SphericalPhi(x), x.z, 0};
    case Chart::Plane: {
      Vec3 d = x - origin;
      return {glm::dot(d, e1), glm::dot(d, e2), glm::dot(d, normal)};
    }
  }
  return Vec3(std::numeric_limits<double>::quiet_NaN());
}

Vec3 GridMap::FromAxes(const Vec3& c) const {
  switch (chart) {
    case Chart::Cartesian:
      return c;
    case Chart::Spherical:
      return SphericalDirection(SafeSqrt(OneMinusSqr(c.y)), c.y, c.x);
    case Chart::Plane:
      return origin + c.x * e1 + c.y * e2;
  }
  return Vec3(std::numeric_limits<double>::quiet_NaN());
}

Vec3 GridMap::ToGrid(const Vec3& x) const {
  Vec3 c = ToAxes(x), s(0.0);
  for (int k = 0; k < dims; ++k) s[k] = axes[k].ToGrid(c[k]);
  return s;
}

Vec3 GridMap::FromGrid(const Vec3& s, double* jacobian) const {
  Vec3 c(0.0);
  *jacobian = 1;
  for (int k = 0; k < dims; ++k) {
    double dc_ds = 0;
    c[k] = axes[k].FromGrid(s[k], &dc_ds);
    *jacobian *= dc_ds;
  }
  return FromAxes(c);
}

GridMap MakeGridMap(Domain domain, const WarpParams& params) {
  using enum GridAxis::Scale;  // Atan, HalfAtan
  GridMap map;
  switch (domain) {
    case Domain::Square:
      map.axes = {LinearAxis("x", 0, 1), LinearAxis("y", 0, 1)};
      break;
    case Domain::Cube:
      map.dims = 3;
      map.axes = {LinearAxis("x", 0, 1), LinearAxis("y", 0, 1), LinearAxis("z", 0, 1)};
      break;
    case Domain::Disk:
      map.axes = {LinearAxis("x", -1, 1), LinearAxis("y", -1, 1)};
      break;
    case Domain::Hemisphere:
    case Domain::Sphere:
      map.chart = Chart::Spherical;
      map.axes = {LinearAxis("phi", 0, 2 * Pi<double>),
                  LinearAxis("cos theta", domain == Domain::Sphere ? -1 : 0, 1)};
      break;
    case Domain::Strip:
      map.axes = {LinearAxis("x", 0, 1), UnboundedAxis("y", HalfAtan)};
      break;
    case Domain::Plane:
      map.axes = {UnboundedAxis("x", Atan), UnboundedAxis("y", Atan)};
      break;
    case Domain::Space:
      map.dims = 3;
      map.axes = {UnboundedAxis("x", Atan), UnboundedAxis("y", Atan), UnboundedAxis("z", Atan)};
      break;
    case Domain::Triangle:
      map.chart = Chart::Plane;
      SetTriangleFrame(params, map);
      break;
  }
  return map;
}

int Histogram::CellOf(const Vec3& x) const {
  Vec3 s = map.ToGrid(x);
  std::array<int, 3> cell{0, 0, 0};
  for (int k = 0; k < map.dims; ++k) {
    if (!(s[k] >= -kEdgeSlack && s[k] <= 1 + kEdgeSlack)) return -1;  // NaN is outside too
    cell[k] = std::clamp(static_cast<int>(s[k] * resolution[k]), 0, resolution[k] - 1);
  }
  return Index(cell[0], cell[1], cell[2]);
}

std::string Histogram::DescribeCell(int cell) const {
  std::array<int, 3> ijk{cell % resolution[0], cell / resolution[0] % resolution[1],
                         cell / (resolution[0] * resolution[1])};
  std::string out = map.dims == 3 ? fmt::format("cell ({}, {}, {}):", ijk[0], ijk[1], ijk[2])
                                  : fmt::format("cell ({}, {}):", ijk[0], ijk[1]);
  for (int k = 0; k < map.dims; ++k) {
    out += k == 0 ? " " : ", ";
    out += DescribeRange(map.axes[k], double(ijk[k]) / resolution[k],
                         double(ijk[k] + 1) / resolution[k]);
  }
  return out;
}

std::array<int, 3> GridResolution(Domain domain, int n) {
  switch (domain) {
    case Domain::Hemisphere:
    case Domain::Sphere:
      return {2 * n + 1, n, 1};
    case Domain::Cube:
    case Domain::Space: {
      int m = std::max(3, (n / 5) | 1);
      return {m, m, m};
    }
    default:
      return {n, n, 1};
  }
}

Histogram ExpectedHistogram(const Warp& warp, const WarpParams& params, int n, double samples) {
  Histogram h;
  h.map = MakeGridMap(warp.domain(), params);
  h.resolution = GridResolution(warp.domain(), n);
  h.observed.assign(h.size(), 0.0);
  h.expected.assign(h.size(), 0.0);
  const auto& [nx, ny, nz] = h.resolution;
  const double unit = 1 / std::max(samples, 1.0);
  auto density = [&](const Vec3& s) {
    double jacobian = 0;
    Vec3 x = h.map.FromGrid(s, &jacobian);
    double pdf = warp.pdf(x, params);
    return pdf == 0 ? 0.0 : pdf * jacobian;  // 0 * an infinite Jacobian is still no mass
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Vec3 lo(double(i) / nx, double(j) / ny, double(k) / nz);
        Vec3 hi(double(i + 1) / nx, double(j + 1) / ny, double(k + 1) / nz);
        h.expected[h.Index(i, j, k)] = samples * IntegrateBox(density, lo, hi, h.map.dims, unit);
      }
  return h;
}

int AddObserved(Histogram& h, std::span<const Vec3> points) {
  int outside = 0;
  for (const Vec3& x : points) {
    int cell = h.CellOf(x);
    if (cell < 0) {
      ++outside;
    } else {
      h.observed[cell] += 1;
    }
  }
  return outside;
}

}  // namespace warpreel
