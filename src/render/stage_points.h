#pragma once
// Where every point is at each stage: the stage's warp applied to the point's uniforms, in the
// warp's own domain, and the embedding of that domain into the drawn world (about [-1, 1]^3).
#include <memory>
#include <mutex>
#include <vector>

#include "math/pointsets.h"
#include "scene/scene.h"

namespace warpreel {

class LabelBook;

/// The samples of one stage with the given parameters, in the warp's domain.
std::vector<Vec3> SampleStage(const Stage& stage, const WarpParams& params, const PointSet& points);
/// The same into out, reusing its storage (a keyframed stage is sampled every frame).
void SampleStage(const Stage& stage, const WarpParams& params, const PointSet& points,
                 std::vector<Vec3>& out);

/// The density the stage's map derives at every point (stats/jacobian.h), as a multiple of the
/// uniform density of its domain (1/area of the disk, the triangle, 1/(2 pi) on the hemisphere;
/// the median density on unbounded domains): 1 is uniform, 2 twice as crowded. NaN where the map
/// has no square Jacobian or a point's stencil straddles a branch.
std::vector<double> RelativeDensities(const Stage& stage, const WarpParams& params,
                                      const PointSet& points);
/// Densities of the stage's map, made relative as RelativeDensities does, in place.
void ToRelative(const Stage& stage, const WarpParams& params, std::vector<double>& densities);

/// Domain coordinates to world coordinates for drawing, for one stage with one set of parameters
/// (worked out once for many points: a triangle's box, the domain). Triangles are centred and
/// scaled by their vertices; unbounded domains are shrunk so about 2.5 standard units fit the
/// unit box.
class Embedding {
 public:
  Embedding(const Stage& stage, const WarpParams& params);
  Domain domain() const { return domain_; }
  Vec3 operator()(const Vec3& x) const {
    constexpr double kStandardUnits = 2.5;
    switch (domain_) {
      case Domain::Square:
        return {2 * x.x - 1, 2 * x.y - 1, 0};
      case Domain::Cube:
        return 2.0 * x - 1.0;
      case Domain::Strip:
        return {2 * x.x - 1, 2 * x.y / (2 * kStandardUnits) - 1, 0};
      case Domain::Plane:
        return {x.x / kStandardUnits, x.y / kStandardUnits, 0};
      case Domain::Space:
        return x / kStandardUnits;
      case Domain::Triangle:
        return (x - centre_) / scale_;
      default:
        return x;
    }
  }

 private:
  Domain domain_;
  Vec3 centre_{0, 0, 0};
  double scale_ = 1;
};

/// True for stages drawn in 3D (hemisphere, sphere, cube, R^3), false for planar ones.
bool IsSpatial(Domain d);

/// The point set of a scene and each stage's samples, computed once on first use (thread-safe).
/// Keyframed stages are sampled per frame instead.
class StageCache {
 public:
  explicit StageCache(const Scene& scene);
  const Scene& scene() const { return *scene_; }
  const PointSet& points() const { return points_; }
  /// The samples (domain coordinates) of panel p, stage k with its fixed parameters.
  const std::vector<Vec3>& samples(int p, int k) const;
  /// RelativeDensities of panel p, stage k with its fixed parameters.
  const std::vector<double>& densities(int p, int k) const;
  /// The scene's labels with math, typeset before the first frame (see render/labels.h); the
  /// composer draws labels as written without them (--math plain, or a scene without math).
  void set_labels(std::shared_ptr<const LabelBook> labels) { labels_ = std::move(labels); }
  const LabelBook* labels() const { return labels_.get(); }

 private:
  struct Entry {
    std::once_flag once, density_once;
    std::vector<Vec3> samples;
    std::vector<double> densities;
  };
  const Scene* scene_;
  PointSet points_;
  std::vector<std::vector<std::unique_ptr<Entry>>> entries_;
  std::shared_ptr<const LabelBook> labels_;
};

}  // namespace warpreel
