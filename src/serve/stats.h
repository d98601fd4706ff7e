#pragma once
// The chi-square verdict of the stage a view shows, and its histogram beside the integrated pdf.
// The test draws its own independent samples (a stratified pattern would pass any test), so the
// result depends only on the warp and its parameters and is cached across requests.
#include <list>
#include <memory>
#include <mutex>
#include <string>

#include "render/drawlist.h"
#include "serve/query.h"
#include "stats/chi2.h"

namespace warpreel::serve {

/// Independent samples per test: enough for a 51-cell grid, quick enough for a slider.
inline constexpr std::uint64_t kChiSquareSamples = 200'000;

/// The stage a view shows and its parameters at that moment (keyframes applied).
struct ViewedStage {
  int panel = 0, stage = 0;  ///< 0-based
  const Stage* data = nullptr;
  WarpParams params;
};

/// The stage of the query's still, or the one the panel's timeline is on at the query's frame.
ViewedStage StageOfView(const Scene& scene, const ViewQuery& query);

/// A test's verdict with the counts it was computed from.
struct StageStats {
  ChiSquareResult result;
  Histogram histogram;
};

/// A chi-square test of the warp at these parameters, kChiSquareSamples independent samples.
StageStats TestStage(const Warp& warp, const WarpParams& params);

/// The most recent results by warp and exact parameters.
class StatsCache {
 public:
  /// The cached result, or a new test run (outside the lock; a race runs it twice, harmlessly).
  std::shared_ptr<const StageStats> Get(const Warp& warp, const WarpParams& params);

 private:
  static constexpr std::size_t kCapacity = 64;
  std::mutex mutex_;
  std::list<std::pair<std::string, std::shared_ptr<const StageStats>>> entries_;  ///< newest first
};

/// GET /api/stats: the verdict and the numbers behind it, as JSON.
std::string StatsJson(const ViewedStage& viewed, const StageStats& stats);

/// The observed histogram beside the expected counts, on one colour scale (Nori's warptest).
DrawList HistogramDrawList(const ViewedStage& viewed, const StageStats& stats, int width,
                           int height);

}  // namespace warpreel::serve
