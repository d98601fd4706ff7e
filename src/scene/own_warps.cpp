#include "scene/own_warps.h"

#include <cmath>

#include "formula/formula_warp.h"
#include "math/names.h"
#include "scene/toml_nodes.h"

namespace warpreel {
namespace {

constexpr std::string_view kWarpKeys[] = {"name",   "domain", "params", "let",
                                          "sample", "pdf",    "inverse"};
constexpr std::string_view kParamKeys[] = {"value", "min", "max"};
constexpr std::size_t kMaxOwnWarps = 64;

/// The formula a string node holds, placed at its first character: the column after the quote
/// (one for "..." and '...', three for """ and ''' strings, whose text starts on the next line
/// when it starts with a newline; there the position is the string's own).
formula::Formula FormulaAt(const toml::node& node, std::string_view key) {
  formula::Formula f;
  f.text = StringAt(node, key);
  const toml::source_region& at = node.source();
  f.file = at.path ? *at.path : std::string("<scene>");
  f.line = static_cast<int>(at.begin.line);
  f.column = static_cast<int>(at.begin.column) + 1;
  if (at.end.line > at.begin.line) f.column += 2;
  return f;
}

std::vector<formula::Formula> FormulasAt(const toml::node& node, std::string_view key) {
  std::vector<formula::Formula> out;
  if (node.is_string()) FailAt(node.source(), "{} is a list of formulas: [\"...\", \"...\"]", key);
  for (const toml::node& f : ArrayAt(node, key)) out.push_back(FormulaAt(f, key));
  return out;
}

formula::Parameter ParameterAt(std::string_view name, const toml::node& node) {
  formula::Parameter p;
  p.name = std::string(name);
  p.where = Where(node.source());
  if (const toml::table* t = node.as_table()) {
    for (auto&& [k, v] : *t) RejectUnknownKey(k, v, kParamKeys, fmt::format("parameter {}", name));
    const toml::node* value = t->get("value");
    if (!value) FailAt(t->source(), "parameter {} needs value = ... (and may give min, max)", name);
    p.value = NumberAt(*value, "value");
    if (const toml::node* lo = t->get("min")) p.min = NumberAt(*lo, "min");
    if (const toml::node* hi = t->get("max")) p.max = NumberAt(*hi, "max");
    if (!(p.min <= p.max))
      FailAt(t->source(), "parameter {}: min = {} is above max = {}", name, p.min, p.max);
    if (p.value < p.min || p.value > p.max)
      FailAt(value->source(), "parameter {} = {} lies outside its range [{}, {}]", name, p.value,
             p.min, p.max);
  } else {
    p.value = NumberAt(node, name);
  }
  if (!std::isfinite(p.value)) FailAt(node.source(), "parameter {} must be a finite number", name);
  return p;
}

std::shared_ptr<const Warp> OwnWarpAt(const toml::node& node) {
  const toml::table& t = TableAt(node, "a warp");
  for (auto&& [k, v] : t) RejectUnknownKey(k, v, kWarpKeys, "a [[warp]]");
  formula::Spec spec;
  spec.where = Where(t.source());
  const toml::node* name = t.get("name");
  if (!name) FailAt(t.source(), "a [[warp]] needs name = \"...\", the name its stages give");
  spec.name = StringAt(*name, "name");
  if (FindWarp(spec.name))
    FailAt(name->source(), "\"{}\" is a built-in warp's name; give yours another", spec.name);
  const toml::node* domain = t.get("domain");
  if (!domain)
    FailAt(t.source(), "warp \"{}\" needs domain = \"square\" (or disk, sphere, ...)", spec.name);
  const std::string& d = StringAt(*domain, "domain");
  auto named = formula::DomainNamed(d);
  if (!named)
    FailAt(domain->source(),
           "unknown domain \"{}\"{}; one of square, disk, strip, plane, "
           "hemisphere, sphere, cube, space",
           d, DidYouMean(d, formula::DomainNames()));
  spec.domain = *named;
  if (const toml::node* params = t.get("params"))
    for (auto&& [k, v] : TableAt(*params, "params")) spec.params.push_back(ParameterAt(k.str(), v));
  if (const toml::node* lets = t.get("let")) {
    for (formula::Formula& f : FormulasAt(*lets, "let")) {
      auto eq = f.text.find('=');
      // "a = b" binds a; "a == b" has no binding in it
      if (eq == std::string::npos || (eq + 1 < f.text.size() && f.text[eq + 1] == '='))
        throw UserError(
            fmt::format("{}: a let is \"name = formula\", not \"{}\"", f.where(), f.text));
      std::string bound = f.text.substr(0, eq);
      std::size_t lead = bound.find_first_not_of(" \t");
      bound = lead == std::string::npos
                  ? ""
                  : bound.substr(lead, bound.find_last_not_of(" \t") - lead + 1);
      formula::Binding b{bound, f};
      std::size_t start = f.text.find_first_not_of(" \t", eq + 1);
      if (start == std::string::npos) start = f.text.size();
      b.formula.text = f.text.substr(start);
      b.formula.column += static_cast<int>(start);
      spec.lets.push_back(std::move(b));
    }
  }
  const toml::node* sample = t.get("sample");
  if (!sample)
    FailAt(t.source(), "warp \"{}\" needs sample = [\"x formula\", \"y formula\", ...]", spec.name);
  spec.sample = FormulasAt(*sample, "sample");
  if (const toml::node* pdf = t.get("pdf")) spec.pdf = FormulaAt(*pdf, "pdf");
  if (const toml::node* inverse = t.get("inverse")) spec.inverse = FormulasAt(*inverse, "inverse");
  std::shared_ptr<const Warp> warp = formula::FormulaWarp::Compile(std::move(spec));
  // The defaults must give a map that stays finite and on its domain
  if (std::string problem = warp->validate(warp->defaults()); !problem.empty())
    FailAt(t.source(), "warp \"{}\": {}", warp->name(), problem);
  return warp;
}

}  // namespace

std::vector<std::shared_ptr<const Warp>> OwnWarpsAt(const toml::node& list) {
  if (list.is_table())
    FailAt(list.source(), "write [[warp]] with two brackets: a scene's warps are a list of tables");
  const toml::array& a = ArrayAt(list, "warp");
  if (a.size() > kMaxOwnWarps)
    FailAt(list.source(), "{} warps are more than the {} a scene may define", a.size(),
           kMaxOwnWarps);
  std::vector<std::shared_ptr<const Warp>> warps;
  for (const toml::node& node : a) {
    std::shared_ptr<const Warp> w = OwnWarpAt(node);
    for (const auto& other : warps)
      if (other->name() == w->name())
        FailAt(node.source(), "a second warp named \"{}\"", w->name());
    warps.push_back(std::move(w));
  }
  return warps;
}

const Warp* WarpLookup::find(std::string_view name) const {
  for (const auto& w : own)
    if (w->name() == name) return w.get();
  return FindWarp(name);
}

std::vector<std::string_view> WarpLookup::names() const {
  std::vector<std::string_view> names;
  for (const auto& w : own) names.push_back(w->name());
  for (const Warp* w : AllWarps()) names.push_back(w->name());
  return names;
}

}  // namespace warpreel
