#include "render/outlines.h"

#include "render/colormap.h"
#include "render/move.h"
#include "render/stage_points.h"
#include "stats/jacobian.h"
#include "warps/triangle.h"

namespace warpreel {
namespace {

constexpr Rgba kGuide{0.62f, 0.66f, 0.74f, 1.0f};

Rgba Faded(Rgba c, float alpha) {
  c.a *= alpha;
  return c;
}

void AddPath(const std::vector<Vec3>& world, const Camera& camera, Rgba color, float width,
             bool closed, DrawList& list, float dash = 0) {
  Polyline line;
  line.color = color;
  line.width = width;
  line.closed = closed;
  line.dash = dash;
  const CameraFrame frame = camera.Frame();
  for (const Vec3& p : world) line.points.push_back(Vec2f(frame.Project(p)));
  list.items.emplace_back(std::move(line));
}

std::vector<Vec3> Circle(double z, double radius, int n = 128) {
  std::vector<Vec3> c;
  for (int i = 0; i < n; ++i) {
    double phi = 2 * Pi<double> * i / n;
    c.emplace_back(radius * std::cos(phi), radius * std::sin(phi), z);
  }
  return c;
}

// The silhouette of the unit sphere seen along d: the great circle perpendicular to d, keeping
// only the part with z >= min_z (the dome of a hemisphere).
std::vector<std::vector<Vec3>> Limb(const Vec3& d, double min_z) {
  Vec3 e1 = glm::normalize(std::abs(d.z) < 0.999 ? glm::cross(d, Vec3(0, 0, 1)) : Vec3(1, 0, 0));
  Vec3 e2 = glm::cross(d, e1);
  std::vector<std::vector<Vec3>> runs(1);
  for (int i = 0; i <= 256; ++i) {
    double t = 2 * Pi<double> * i / 256;
    Vec3 p = std::cos(t) * e1 + std::sin(t) * e2;
    if (p.z >= min_z)
      runs.back().push_back(p);
    else if (!runs.back().empty())
      runs.emplace_back();
  }
  return runs;
}

}  // namespace

void DrawDomainOutline(const Stage& stage, const WarpParams& params, const Camera& camera,
                       float alpha, float px, DrawList& list) {
  if (alpha <= 0.004f) return;
  Rgba c = Faded(kGuide, 0.55f * alpha), faint = Faded(kGuide, 0.22f * alpha);
  float w = 1.6f * px;
  const Embedding embed(stage, params);
  switch (embed.domain()) {
    case Domain::Square:
      AddPath({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, camera, c, w, true, list);
      break;
    case Domain::Cube: {
      for (int z : {-1, 1})
        AddPath({{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}}, camera, c, w, true, list);
      for (int x : {-1, 1})
        for (int y : {-1, 1}) AddPath({{x, y, -1}, {x, y, 1}}, camera, c, w, false, list);
      break;
    }
    case Domain::Disk:
      AddPath(Circle(0, 1), camera, c, w, true, list);
      break;
    case Domain::Hemisphere: {
      AddPath(Circle(0, 1), camera, c, w, true, list);
      for (auto& run : Limb(camera.ViewDirection(), 0))
        if (run.size() > 1) AddPath(run, camera, c, w, false, list);
      for (double z : {0.5, 0.866})
        AddPath(Circle(z, std::sqrt(1 - z * z)), camera, faint, w * 0.7f, true, list, 5 * px);
      AddPath({{0, 0, 0}, {0, 0, 1.18}}, camera, c, w, false, list);
      Vec2 tip = camera.Project({0, 0, 1.24});
      list.items.emplace_back(Text{Vec2f(tip), "n", kSmallText * px, Faded(kGuide, 0.8f * alpha),
                                   TextAnchor::Center, false});
      break;
    }
    case Domain::Sphere: {
      for (auto& run : Limb(camera.ViewDirection(), -2))
        if (run.size() > 1) AddPath(run, camera, c, w, false, list);
      AddPath(Circle(0, 1), camera, faint, w * 0.7f, true, list, 5 * px);
      AddPath({{0, 0, 0}, {0, 0, 1.25}}, camera, c, w, false, list);
      break;
    }
    case Domain::Strip:
      AddPath({{-1, 1.05, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 1.05, 0}}, camera, c, w, false, list);
      break;
    case Domain::Plane:
      AddPath({{-1.1, 0, 0}, {1.1, 0, 0}}, camera, c, w, false, list);
      AddPath({{0, -1.1, 0}, {0, 1.1, 0}}, camera, c, w, false, list);
      for (double r : {1.0, 2.0})
        AddPath(Circle(0, r / 2.5), camera, faint, w * 0.7f, true, list, 5 * px);
      break;
    case Domain::Space:
      for (int axis = 0; axis < 3; ++axis) {
        Vec3 a(0), b(0);
        a[axis] = -1.1, b[axis] = 1.1;
        AddPath({a, b}, camera, c, w, false, list);
      }
      break;
    case Domain::Triangle: {
      const auto [p, q, r] = TriangleVertices(params);
      AddPath({embed(p), embed(q), embed(r)}, camera, c, w, true, list);
    } break;
  }
}

namespace {

constexpr int kGridSteps = 96;     // points along each line
constexpr int kCellEdgeSteps = 6;  // points along each edge of a shaded cell
constexpr double kEdge = 1e-3;     // keeps unbounded warps finite at u = 0 and 1

}  // namespace

WarpedGrid PrepareWarpedGrid(const Stage& a, const WarpParams& pa, const Stage& b,
                             const WarpParams& pb, int resolution, bool shade) {
  WarpedGrid grid;
  grid.resolution = resolution;
  grid.shade = shade;
  const Embedding embed_a(a, pa), embed_b(b, pb);
  auto add = [&](const double(&u)[4], std::vector<Vec3>& in_a, std::vector<Vec3>& in_b) {
    in_a.push_back(embed_a(a.warp->sample(std::span<const double>(u, 4), pa)));
    in_b.push_back(embed_b(b.warp->sample(std::span<const double>(u, 4), pb)));
  };
  if (shade) {
    // Each cell's density at its centre in both stages, relative to uniform on each domain
    const int n = resolution;
    grid.density_a.resize(static_cast<std::size_t>(n) * n), grid.density_b.resize(n * n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double u[4] = {(i + 0.5) / n, (j + 0.5) / n, 0.5, 0.5};
        grid.density_a[j * n + i] = DensityFromMap(*a.warp, pa, {u, 4}).density;
        grid.density_b[j * n + i] = DensityFromMap(*b.warp, pb, {u, 4}).density;
      }
    ToRelative(a, pa, grid.density_a), ToRelative(b, pb, grid.density_b);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        // Round the cell's four edges, each bent by the map
        const double c0[2] = {double(i) / n, double(j) / n},
                     c1[2] = {double(i + 1) / n, double(j + 1) / n};
        const double corners[5][2] = {
            {c0[0], c0[1]}, {c1[0], c0[1]}, {c1[0], c1[1]}, {c0[0], c1[1]}, {c0[0], c0[1]}};
        for (int e = 0; e < 4; ++e)
          for (int k = 0; k < kCellEdgeSteps; ++k) {
            double t = double(k) / kCellEdgeSteps;
            double u[4] = {std::clamp(corners[e][0] + (corners[e + 1][0] - corners[e][0]) * t,
                                      kEdge, 1 - kEdge),
                           std::clamp(corners[e][1] + (corners[e + 1][1] - corners[e][1]) * t,
                                      kEdge, 1 - kEdge),
                           0.5, 0.5};
            add(u, grid.cells_a, grid.cells_b);
          }
      }
  }
  for (int axis = 0; axis < 2; ++axis)
    for (int j = 0; j <= resolution; ++j)
      for (int i = 0; i <= kGridSteps; ++i) {
        double fixed = std::clamp(static_cast<double>(j) / resolution, kEdge, 1 - kEdge);
        double moving = std::clamp(static_cast<double>(i) / kGridSteps, kEdge, 1 - kEdge);
        double u[4] = {axis == 0 ? fixed : moving, axis == 0 ? moving : fixed, 0.5, 0.5};
        add(u, grid.lines_a, grid.lines_b);
      }
  return grid;
}

void DrawWarpedGrid(const WarpedGrid& grid, const Stage& a, const WarpParams& pa, const Stage& b,
                    const WarpParams& pb, double s, const Camera& camera, float px,
                    DrawList& list) {
  Rgba color = Faded(kGuide, 0.30f);
  const Embedding embed_a(a, pa), embed_b(b, pb);
  const StageMove move(b, pb, embed_a.domain(), embed_b.domain());
  if (grid.shade) {
    const int n = grid.resolution;
    const CameraFrame frame = camera.Frame();
    constexpr int kPoints = 4 * kCellEdgeSteps;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double la = std::log2(grid.density_a[j * n + i]), lb = std::log2(grid.density_b[j * n + i]);
        if (!std::isfinite(la)) la = lb;
        if (!std::isfinite(lb)) lb = la;
        if (!std::isfinite(la)) continue;
        Polyline cell;
        cell.width = 0;
        cell.closed = true;
        cell.fill = Faded(ColorOfDensity(std::exp2(la + (lb - la) * s)), 0.45f);
        const std::size_t first = static_cast<std::size_t>(j * n + i) * kPoints;
        for (std::size_t k = first; k < first + kPoints; ++k)
          cell.points.push_back(Vec2f(frame.Project(move(grid.cells_a[k], grid.cells_b[k], s))));
        list.items.emplace_back(std::move(cell));
      }
  }
  std::vector<Vec3> world;
  for (std::size_t line = 0; line < grid.lines_a.size(); line += kGridSteps + 1) {
    world.clear();
    for (std::size_t k = line; k < line + kGridSteps + 1; ++k)
      world.push_back(move(grid.lines_a[k], grid.lines_b[k], s));
    AddPath(world, camera, color, 1.0f * px, false, list);
  }
}

void DrawWarpedGrid(const Stage& a, const WarpParams& pa, const Stage& b, const WarpParams& pb,
                    double s, int resolution, const Camera& camera, float px, DrawList& list,
                    bool shade) {
  DrawWarpedGrid(PrepareWarpedGrid(a, pa, b, pb, resolution, shade), a, pa, b, pb, s, camera, px,
                 list);
}

}  // namespace warpreel
