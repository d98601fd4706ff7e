#pragma once
// A chart panel: the histogram of Monte Carlo estimates accumulating as frames advance, with the
// true value, the running mean and the predicted mean marked, and the statistics as text.
#include <vector>

#include "render/drawlist.h"
#include "scene/scene.h"
#include "stats/estimator.h"

namespace warpreel {

/// The estimates of one chart panel, one run per sample count, computed once.
struct ChartData {
  std::vector<EstimatorRun> runs;
  std::array<double, 2> range{0, 1};  ///< x range, shared by the scene's charts unless set
  std::vector<double> bar_scale;      ///< per step: the count drawn at full height, shared too
};

inline constexpr int kChartBins = 41;

/// Runs every step's estimator of each chart panel and settles shared ranges and scales.
std::vector<ChartData> PrepareCharts(const Scene& scene);

/// How many of the M estimates are shown t seconds into a step of the given length.
int EstimatesShown(int m, double t, double step);

/// Draws chart panel at time t into the rectangle [x0, x1] × [y0, y1] (px).
void DrawChart(const ChartPanel& chart, const ChartData& data, double t, double x0, double y0,
               double x1, double y1, float px, DrawList& list);

}  // namespace warpreel
