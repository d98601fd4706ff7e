#include "render/chart.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "render/ticks.h"

namespace warpreel {
namespace {

constexpr Rgba kAxis{0.62f, 0.66f, 0.74f, 0.8f};
constexpr Rgba kText{0.90f, 0.92f, 0.95f, 1.0f};
constexpr Rgba kBar{0.36f, 0.62f, 0.93f, 0.85f};
constexpr Rgba kTruth{1.0f, 1.0f, 1.0f, 0.95f};
constexpr Rgba kMean{0.98f, 0.72f, 0.25f, 1.0f};
constexpr Rgba kPredicted{0.95f, 0.40f, 0.45f, 1.0f};

std::vector<int> Bins(const EstimatorRun& run, int shown, const std::array<double, 2>& range) {
  std::vector<int> bins(kChartBins, 0);
  double width = (range[1] - range[0]) / kChartBins;
  for (int i = 0; i < shown; ++i) {
    double x = (run.values[i] - range[0]) / width;
    if (x >= 0 && x < kChartBins) ++bins[static_cast<int>(x)];
  }
  return bins;
}

void VerticalLine(double x, double y0, double y1, Rgba color, float width, float dash,
                  DrawList& list) {
  list.items.emplace_back(Polyline{{Vec2f(x, y0), Vec2f(x, y1)}, color, width, false, dash});
}

}  // namespace

int EstimatesShown(int m, double t, double step) {
  // Estimates pile up over the first 80% of the step, then the full histogram holds
  double s = std::clamp(t / (0.8 * step), 0.0, 1.0);
  return std::max(1, static_cast<int>(std::lround(s * m)));
}

std::vector<ChartData> PrepareCharts(const Scene& scene) {
  std::vector<ChartData> charts(scene.panels.size());
  double lo = 1e300, hi = -1e300;
  std::size_t steps = 0;
  for (std::size_t p = 0; p < scene.panels.size(); ++p) {
    const auto& chart = scene.panels[p].chart;
    if (!chart) continue;
    for (int n : chart->sample_counts) {
      EstimatorSpec spec = chart->estimator;
      spec.samples = n;
      charts[p].runs.push_back(RunEstimator(spec));
    }
    // The widest spread (the first, smallest N) sets the range every panel shares
    const EstimatorRun& first = charts[p].runs.front();
    double sd = std::sqrt(first.variance);
    lo = std::min({lo, first.truth - 4 * sd, first.predicted_mean - 4 * sd});
    hi = std::max({hi, first.truth + 4 * sd, first.predicted_mean + 4 * sd});
    steps = std::max(steps, chart->sample_counts.size());
  }
  if (!(hi > lo)) lo -= 1, hi += 1;
  std::vector<double> scale(steps, 1.0);
  for (std::size_t p = 0; p < scene.panels.size(); ++p) {
    const auto& chart = scene.panels[p].chart;
    if (!chart) continue;
    charts[p].range = chart->range.value_or(std::array<double, 2>{lo, hi});
    for (std::size_t k = 0; k < charts[p].runs.size(); ++k) {
      const EstimatorRun& run = charts[p].runs[k];
      std::vector<int> bins = Bins(run, static_cast<int>(run.values.size()), charts[p].range);
      scale[k] =
          std::max(scale[k], static_cast<double>(*std::max_element(bins.begin(), bins.end())));
    }
  }
  for (ChartData& c : charts) c.bar_scale = scale;
  return charts;
}

void DrawChart(const ChartPanel& chart, const ChartData& data, double t, double x0, double y0,
               double x1, double y1, float px, DrawList& list) {
  int k = std::min(static_cast<int>(t / chart.step), static_cast<int>(data.runs.size()) - 1);
  const EstimatorRun& run = data.runs[k];
  int m = static_cast<int>(run.values.size());
  int shown = EstimatesShown(m, t - k * chart.step, chart.step);
  const auto& range = data.range;
  // Room below the plot for the tick labels and one line per statistic and earlier step
  double text_h = 26 * px;
  int lines = 3 + static_cast<int>(data.runs.size()) - 1;
  double plot_y1 = y1 - (lines + 1.5) * 1.2 * text_h, plot_y0 = y0 + 1.0 * text_h;
  auto sx = [&](double v) { return x0 + (v - range[0]) / (range[1] - range[0]) * (x1 - x0); };

  // Bars, on the scale of the fullest histogram of this step across panels
  std::vector<int> bins = Bins(run, shown, range);
  double bar_w = (x1 - x0) / kChartBins;
  double full = data.bar_scale[k] / 0.92;
  for (int i = 0; i < kChartBins; ++i) {
    if (!bins[i]) continue;
    double h = (plot_y1 - plot_y0) * bins[i] / full;
    list.items.emplace_back(Rect{Vec2f(x0 + i * bar_w + 0.5f * px, plot_y1 - h),
                                 Vec2f(x0 + (i + 1) * bar_w - 0.5f * px, plot_y1), kBar});
  }
  // The axis, with ticks at round numbers
  list.items.emplace_back(
      Polyline{{Vec2f(x0, plot_y1), Vec2f(x1, plot_y1)}, kAxis, 1.5f * px, false, 0});
  for (const AxisTick& tick : NiceTicks(range[0], range[1])) {
    VerticalLine(sx(tick.value), plot_y1, plot_y1 + 6 * px, kAxis, 1.5f * px, 0, list);
    list.items.emplace_back(Text{Vec2f(sx(tick.value), plot_y1 + text_h * 1.0), tick.text,
                                 kSmallText * px, kAxis, TextAnchor::Center, false});
  }
  // Markers: the truth, the running mean, and the mean the seed predicts when it differs
  double mean = 0;
  for (int i = 0; i < shown; ++i) mean += run.values[i];
  mean /= shown;
  VerticalLine(sx(run.truth), plot_y0, plot_y1, kTruth, 2 * px, 6 * px, list);
  bool biased =
      std::abs(run.predicted_mean - run.truth) > 1e-12 * std::max(1.0, std::abs(run.truth));
  if (biased)
    VerticalLine(sx(run.predicted_mean), plot_y0, plot_y1, kPredicted, 2 * px, 3 * px, list);
  VerticalLine(sx(mean), plot_y0, plot_y1, kMean, 2.5f * px, 0, list);

  // The statistics, computed from the estimates shown and from the seed's formulas
  double var = 0;
  for (int i = 0; i < shown; ++i) var += (run.values[i] - mean) * (run.values[i] - mean);
  var = shown > 1 ? var / (shown - 1) : 0.0;
  double ci = 2.576 * std::sqrt(var / shown);
  const EstimatorSpec& e = chart.estimator;
  double cx = (x0 + x1) / 2, y = plot_y1 + 2.3 * text_h;
  auto line = [&](std::string s, Rgba c) {
    list.items.emplace_back(
        Text{Vec2f(cx, y), std::move(s), kSmallText * px, c, TextAnchor::Center, false});
    y += 1.2 * text_h;
  };
  line(fmt::format("N = {} samples,  {} of {} estimates",
                   data.runs[k].values.empty() ? 0 : chart.sample_counts[k], shown, m),
       kText);
  if (e.quantity == Quantity::Integral) {
    line(fmt::format("mean {:.4f} ± {:.4f}   exact {:.4f}", mean, ci, run.truth), kMean);
    line(fmt::format("Var measured {:.4g}   predicted (E[(f/p)²] − A²)/N = {:.4g}", var,
                     run.predicted_variance),
         kText);
  } else {
    line(fmt::format("mean {:.4f} ± {:.4f}   true gradient f′(I)·I′ = {:.4f}", mean, ci, run.truth),
         kMean);
    if (biased)
      line(fmt::format("offset {:+.4f}   Cov(⟨I⟩, ⟨I′⟩) = {:+.4f}", mean - run.truth,
                       run.predicted_mean - run.truth),
           kPredicted);
    else
      line(fmt::format("offset {:+.4f}   expected 0 (independent samples)", mean - run.truth),
           kText);
  }
  // Earlier steps, so the 1/N shrinkage reads as a column
  for (int j = 0; j < k; ++j) {
    const EstimatorRun& r = data.runs[j];
    line(e.quantity == Quantity::Integral
             ? fmt::format("N = {}: Var {:.4g} (predicted {:.4g})", chart.sample_counts[j],
                           r.variance, r.predicted_variance)
             : fmt::format("N = {}: mean {:.4f}, predicted {:.4f}", chart.sample_counts[j], r.mean,
                           r.predicted_mean),
         Rgba{0.7f, 0.72f, 0.78f, 0.9f});
  }
  if (!chart.label.empty())
    list.items.emplace_back(Text{Vec2f(cx, y0 + 0.2 * text_h), chart.label, kSmallText * px, kAxis,
                                 TextAnchor::Center, false});
}

}  // namespace warpreel
