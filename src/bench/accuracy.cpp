// Bench section 2: how faithfully N points show a stage's density, against what drawing them
// costs. The distance is between the stage's histogram and its pdf integrated over the same
// cells; the cost is one 1080p frame of that stage.
#include <fmt/format.h>
#include <cmath>
#include <vector>

#include "anim/timeline.h"
#include "bench/bench.h"
#include "render/compose.h"
#include "render/raster.h"
#include "scene/load.h"
#include "stats/chi2.h"
#include "stats/grid.h"

namespace warpreel::bench {
namespace {

/// A stage of a built-in scene, and the moment of it that is measured.
struct StageCase {
  const char* scene;
  int panel, stage;  ///< 0-based
  double local_t;    ///< seconds into the stage's span, for keyframed parameters
  double frame_t;    ///< scene time of the frame drawn for the cost; < 0 draws the stage's still
  const char* what;
};

// The teaser's three stages, and GGX where its roughness is most anisotropic (alpha 0.8 x 0.15).
constexpr StageCase kCases[] = {
    {"cosine_hemisphere", 0, 0, 0, -1, "teaser 1: square"},
    {"cosine_hemisphere", 0, 1, 0, -1, "teaser 2: uniform_hemisphere"},
    {"cosine_hemisphere", 0, 2, 0, -1, "teaser 3: cosine_hemisphere"},
    {"ggx", 0, 1, 7, 8, "ggx: ggx_ndf αx=0.8 αy=0.15"},
};

// Cells per axis of a planar grid (the hemisphere's is 23 x 11): a few points per cell at N = 1k,
// so that the chi-square test still has cells expecting 5 or more after pooling.
constexpr int kResolution = 11;

struct Distance {
  double total_variation = 0;  ///< half the L1 distance between histogram and pdf, as masses
  double chi2_per_dof = 0;     ///< Pearson's statistic over its degrees of freedom (pooled)
};

/// The distance between the histogram of x and the cell probabilities of expected (scaled).
Distance Measure(const Histogram& cells, const std::vector<double>& probability,
                 const std::vector<Vec3>& x) {
  std::vector<double> observed(probability.size(), 0.0);
  double outside = 0;
  for (const Vec3& p : x) {
    int c = cells.CellOf(p);
    if (c < 0)
      outside += 1;
    else
      observed[c] += 1;
  }
  const double n = static_cast<double>(x.size());
  Distance d;
  double l1 = outside / n;
  std::vector<double> expected(probability.size());
  for (std::size_t c = 0; c < probability.size(); ++c) {
    l1 += std::abs(observed[c] / n - probability[c]);
    expected[c] = probability[c] * n;
  }
  d.total_variation = l1 / 2;
  PooledStatistic s = PoolCells(observed, expected, 5);
  d.chi2_per_dof = s.dof > 0 ? s.statistic / s.dof : std::numeric_limits<double>::quiet_NaN();
  return d;
}

}  // namespace

Table AccuracyTable(const Context& context) {
  Table table;
  table.id = "accuracy";
  table.title =
      "2. Points versus picture: histogram-vs-pdf distance against N, and the cost of a 1080p "
      "frame";
  table.columns = {"stage",          "N",          "TV",        "χ²/dof",
                   "TV independent", "compose ms", "raster ms", "frame ms"};
  const int repeats = context.quick ? 1 : 3;
  const std::vector<int> counts = {1000, 4000, 16000, 64000, 256000};

  for (const StageCase& c : kCases) {
    // The pdf over the cells, integrated once for the stage (it does not depend on N)
    Scene base = LoadScene(c.scene);
    const Stage& stage = base.panels[c.panel].stages[c.stage];
    const WarpParams params = stage.tracks.empty() ? stage.params : ParamsAt(stage, c.local_t);
    Histogram cells = ExpectedHistogram(*stage.warp, params, kResolution, counts.back());
    std::vector<double> probability = cells.expected;
    for (double& p : probability) p /= counts.back();

    for (int n : counts) {
      Scene scene = LoadScene(c.scene, {fmt::format("points.count={}", n)});
      const Stage& s = scene.panels[c.panel].stages[c.stage];
      StageCache cache(scene);
      const std::vector<Vec3> x = SampleStage(s, params, cache.points());
      Distance d = Measure(cells, probability, x);
      // The same count of independent uniforms: what stratification buys
      PointSet independent = GeneratePoints(Pattern::Independent, n, scene.dimension, scene.seed);
      Distance di = Measure(cells, probability, SampleStage(s, params, independent));

      Composer composer(cache, 1920, 1080);
      auto compose = [&] {
        return c.frame_t < 0 ? composer.still(c.panel, c.stage) : composer.frame(c.frame_t);
      };
      Rasterizer rasterizer;
      DrawList list = compose();
      rasterizer.draw(list);  // builds the dot sprites, as the first frames of a video do
      const double compose_s = BestOf(repeats, [&] { list = compose(); });
      const double raster_s = BestOf(repeats, [&] { rasterizer.draw(list); });
      table.rows.push_back({Label(c.what), Number(n, "{:.0f}"), Number(d.total_variation, "{:.4f}"),
                            std::isnan(d.chi2_per_dof) ? None() : Number(d.chi2_per_dof, "{:.3f}"),
                            Number(di.total_variation, "{:.4f}"), Number(compose_s * 1e3, "{:.1f}"),
                            Number(raster_s * 1e3, "{:.1f}"),
                            Number((compose_s + raster_s) * 1e3, "{:.1f}")});
    }
  }
  table.notes = {
      fmt::format(
          "Cells: the chi-square grid at resolution {} (equal solid angle on the hemisphere); TV = "
          "½ Σ "
          "|observed/N − ∫pdf|, 0 is exact; χ²/dof ≈ 1 is independent-sample noise, below 1 is the "
          "stratification of the scene's jittered points.",
          kResolution),
      fmt::format("Cost: one 1920x1080 frame of that stage on one thread, best of {} (the ggx "
                  "frame has two panels, "
                  "so twice the dots).",
                  repeats)};
  return table;
}

}  // namespace warpreel::bench
