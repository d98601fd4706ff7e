#include "render/stage_points.h"

#include <algorithm>
#include <cmath>

#include "stats/jacobian.h"

#include "warps/triangle.h"

namespace warpreel {

std::vector<Vec3> SampleStage(const Stage& stage, const WarpParams& params,
                              const PointSet& points) {
  std::vector<Vec3> out;
  SampleStage(stage, params, points, out);
  return out;
}

void SampleStage(const Stage& stage, const WarpParams& params, const PointSet& points,
                 std::vector<Vec3>& out) {
  out.resize(static_cast<std::size_t>(points.size()));
  const Warp& warp = *stage.warp;
  if (stage.precision == Precision::Float) {
    for (int i = 0; i < points.size(); ++i) {
      const double* u = points.point(i);
      float uf[4] = {static_cast<float>(u[0]), static_cast<float>(u[1]), static_cast<float>(u[2]),
                     static_cast<float>(u[3])};
      // Rounding to float can reach 1.0, outside [0, 1)
      for (float& x : uf) x = std::min(x, OneMinusEpsilon<float>);
      out[i] = Vec3(warp.sample(std::span<const float>(uf, 4), params));
    }
  } else {
    warp.sample_each(points.u.data(), 4, points.size(), params, out.data());
  }
}

bool IsSpatial(Domain d) {
  return d == Domain::Hemisphere || d == Domain::Sphere || d == Domain::Cube || d == Domain::Space;
}

Embedding::Embedding(const Stage& stage, const WarpParams& params) : domain_(stage.warp->domain()) {
  if (domain_ != Domain::Triangle) return;
  const auto [p, q, r] = TriangleVertices(params);
  Vec3 lo = glm::min(p, glm::min(q, r));
  Vec3 hi = glm::max(p, glm::max(q, r));
  centre_ = (lo + hi) / 2.0;
  double half = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) / 2;
  scale_ = half > 0 ? half : 1.0;
}

StageCache::StageCache(const Scene& scene) : scene_(&scene) {
  points_ = scene.pattern == Pattern::Explicit
                ? ExplicitPoints(scene.explicit_u, scene.dimension)
                : GeneratePoints(scene.pattern, scene.count, scene.dimension, scene.seed);
  for (const Panel& panel : scene.panels) {
    entries_.emplace_back();
    for (std::size_t k = 0; k < panel.stages.size(); ++k)
      entries_.back().push_back(std::make_unique<Entry>());
  }
}

std::vector<double> RelativeDensities(const Stage& stage, const WarpParams& params,
                                      const PointSet& points) {
  std::vector<double> out(static_cast<std::size_t>(points.size()));
  for (int i = 0; i < points.size(); ++i)
    out[i] = DensityFromMap(*stage.warp, params, {points.point(i), 4}).density;
  ToRelative(stage, params, out);
  return out;
}

void ToRelative(const Stage& stage, const WarpParams& params, std::vector<double>& out) {
  double uniform = 0;
  switch (stage.warp->domain()) {
    case Domain::Square:
    case Domain::Cube:
      uniform = 1;
      break;
    case Domain::Disk:
      uniform = 1 / Pi<double>;
      break;
    case Domain::Hemisphere:
      uniform = 1 / (2 * Pi<double>);
      break;
    case Domain::Sphere:
      uniform = 1 / (4 * Pi<double>);
      break;
    case Domain::Triangle:
      uniform = 1 / TriangleGeometry(params).Area();
      break;
    default: {
      std::vector<double> finite;
      for (double d : out)
        if (std::isfinite(d)) finite.push_back(d);
      if (finite.empty()) return;
      std::nth_element(finite.begin(), finite.begin() + finite.size() / 2, finite.end());
      uniform = finite[finite.size() / 2];
    }
  }
  for (double& d : out) d /= uniform;
}

const std::vector<double>& StageCache::densities(int p, int k) const {
  Entry& e = *entries_[p][k];
  std::call_once(e.density_once, [&] {
    const Stage& stage = scene_->panels[p].stages[k];
    e.densities = RelativeDensities(stage, stage.params, points_);
  });
  return e.densities;
}

const std::vector<Vec3>& StageCache::samples(int p, int k) const {
  Entry& e = *entries_[p][k];
  std::call_once(e.once, [&] {
    const Stage& stage = scene_->panels[p].stages[k];
    e.samples = SampleStage(stage, stage.params, points_);
  });
  return e.samples;
}

}  // namespace warpreel
