// Chart panels: [[panel]] kind = "histogram", an estimator described as data.
#include <algorithm>

#include "math/names.h"
#include "scene/load.h"
#include "scene/own_warps.h"
#include "scene/scene.h"
#include "scene/toml_nodes.h"

namespace warpreel {
namespace {

constexpr std::string_view kChartKeys[] = {"kind",      "title",   "label",     "warp", "quantity",
                                           "integrand", "samples", "estimates", "seed", "step",
                                           "range",     "theta",   "target"};
constexpr std::string_view kQuantities[] = {"integral", "gradient_correlated",
                                            "gradient_independent"};
constexpr long kMaxWork = 50'000'000;  // samples drawn per chart, M × ΣN

}  // namespace

Panel ChartPanelAt(const toml::table& t, const WarpLookup& warps) {
  Panel panel;
  ChartPanel chart;
  EstimatorSpec& e = chart.estimator;
  const std::string& kind = StringAt(*t.get("kind"), "kind");
  if (kind != "histogram")
    FailAt(t.get("kind")->source(), "unknown panel kind \"{}\"; the one kind is \"histogram\"",
           kind);
  const toml::node* warp = t.get("warp");
  if (!warp)
    FailAt(t.source(),
           "a histogram panel needs warp = \"uniform_hemisphere\" (the sampling technique)");
  const std::string& name = StringAt(*warp, "warp");
  e.warp = warps.find(name);
  if (!e.warp) {
    std::vector<std::string_view> names = warps.names();
    FailAt(warp->source(), "unknown warp \"{}\"{}", name, DidYouMean(name, names));
  }
  if (e.warp->domain() != Domain::Hemisphere)
    FailAt(warp->source(), "estimators integrate over the hemisphere; {} samples the {}", name,
           DomainName(e.warp->domain()));
  e.params = e.warp->defaults();
  std::vector<std::string_view> allowed(std::begin(kChartKeys), std::end(kChartKeys));
  for (const ParamSpec& p : e.warp->params()) allowed.push_back(p.name);
  for (auto&& [k, v] : t) {
    RejectUnknownKey(k, v, allowed, "a histogram panel");
    std::string_view key = k.str();
    auto positive = [&, &v = v](long limit) {  // clang before 16 cannot capture a binding
      long n = IntegerAt(v, key);
      if (n < 1 || n > limit) FailAt(v.source(), "{} must lie in [1, {}], not {}", key, limit, n);
      return static_cast<int>(n);
    };
    if (key == "title")
      panel.title = TextAt(v, key, kMaxTextBytes), panel.title_where = Where(v.source());
    else if (key == "label")
      chart.label = TextAt(v, key, kMaxTextBytes), chart.label_where = Where(v.source());
    else if (key == "quantity") {
      const std::string& q = StringAt(v, key);
      auto it = std::find(std::begin(kQuantities), std::end(kQuantities), q);
      if (it == std::end(kQuantities))
        FailAt(v.source(), "unknown quantity \"{}\"{}", q, DidYouMean(q, kQuantities));
      e.quantity = static_cast<Quantity>(it - std::begin(kQuantities));
    } else if (key == "integrand") {
      const std::string& i = StringAt(v, key);
      e.integrand = FindIntegrand(i);
      if (!e.integrand) {
        std::vector<std::string_view> names;
        for (const Integrand& known : Integrands()) names.push_back(known.name);
        FailAt(v.source(), "unknown integrand \"{}\"{}", i, DidYouMean(i, names));
      }
    } else if (key == "samples") {
      if (v.is_array()) {
        for (const toml::node& n : *v.as_array()) {
          long x = IntegerAt(n, key);
          if (x < 1 || x > 1'000'000)
            FailAt(n.source(), "samples must lie in [1, 1000000], not {}", x);
          chart.sample_counts.push_back(static_cast<int>(x));
        }
        if (chart.sample_counts.empty()) FailAt(v.source(), "samples needs at least one N");
      } else {
        chart.sample_counts = {positive(1'000'000)};
      }
    } else if (key == "estimates")
      e.estimates = positive(1'000'000);
    else if (key == "seed")
      e.seed = static_cast<std::uint64_t>(positive(1L << 40));
    else if (key == "step") {
      chart.step = NumberAt(v, key);
      if (chart.step <= 0 || chart.step > 600)
        FailAt(v.source(), "step must lie in (0, 600] seconds, not {}", chart.step);
    } else if (key == "range") {
      const toml::array& a = ArrayAt(v, key);
      if (a.size() != 2) FailAt(v.source(), "range is [low, high]");
      std::array<double, 2> r{NumberAt(a[0], key), NumberAt(a[1], key)};
      if (!(r[0] < r[1])) FailAt(v.source(), "range needs low < high, not [{}, {}]", r[0], r[1]);
      chart.range = r;
    } else if (key == "theta") {
      e.gradient.theta = NumberAt(v, key);
      if (e.gradient.theta == 0 || std::abs(e.gradient.theta) > 20)
        FailAt(v.source(), "theta must be non-zero and within ±20, not {}", e.gradient.theta);
    } else if (key == "target") {
      e.gradient.target = NumberAt(v, key);
    } else if (double* x = e.params.Scalar(key)) {
      *x = NumberAt(v, key);
    } else if (Vec3* vec = e.params.Vector(key)) {
      const toml::array& a = ArrayAt(v, key);
      if (a.size() != 3) FailAt(v.source(), "{} is [x, y, z]", key);
      *vec = Vec3(NumberAt(a[0], key), NumberAt(a[1], key), NumberAt(a[2], key));
    }
  }
  if (e.quantity == Quantity::Integral && !e.integrand)
    FailAt(t.source(),
           "a histogram of integral estimates needs integrand = \"lambertian\" or \"sky\"");
  if (chart.sample_counts.empty()) chart.sample_counts = {16};
  if (std::string problem = e.warp->validate(e.params); !problem.empty())
    FailAt(t.source(), "{}: {}", name, problem);
  long work = 0;
  for (int n : chart.sample_counts)
    work +=
        static_cast<long>(n) * e.estimates * (e.quantity == Quantity::GradientIndependent ? 2 : 1);
  if (work > kMaxWork)
    FailAt(t.source(), "estimates × samples = {} draws; keep it under {}", work, kMaxWork);
  e.samples = chart.sample_counts.front();
  panel.chart = std::move(chart);
  return panel;
}

}  // namespace warpreel
