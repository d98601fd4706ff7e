#include "formula/formula_warp.h"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "formula/functions.h"
#include "math/error.h"
#include "math/names.h"
#include "math/per_thread.h"
#include "warps/adapter.h"

namespace warpreel::formula {
namespace {

constexpr std::string_view kDomainNames[] = {"square",     "disk",   "strip", "plane",
                                             "hemisphere", "sphere", "cube",  "space"};
constexpr Domain kDomains[] = {Domain::Square,     Domain::Disk,   Domain::Strip, Domain::Plane,
                               Domain::Hemisphere, Domain::Sphere, Domain::Cube,  Domain::Space};
constexpr std::string_view kUniforms[] = {"u1", "u2", "u3", "u4"};
constexpr std::string_view kCoordinates[] = {"x", "y", "z"};

std::atomic<std::uint64_t> g_next_id{1};

/// What a formula is, for messages: `sample x`, `let "h"`, `pdf`, `inverse u1`.
struct Role {
  std::string what;
  const Formula* formula;
  bool reads_u;  ///< the map's formulas read u and the lets; pdf and inverse read x, y, z
  std::size_t lets_before = 0;  ///< how many lets it may use (all for sample formulas)
};

bool IsIdentifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

/// The byte offset of the first whole-word occurrence of name in text (npos when none).
std::size_t FindName(std::string_view text, std::string_view name) {
  for (std::size_t at = text.find(name); at != std::string_view::npos;
       at = text.find(name, at + 1)) {
    auto word = [&](std::size_t i) {
      return i < text.size() &&
             (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_');
    };
    if ((at == 0 || !word(at - 1)) && !word(at + name.size())) return at;
  }
  return std::string_view::npos;
}

/// muparser's message without its own "at position N" (the file:line:col says where).
std::string ParserMessage(const mu::Parser::exception_type& e) {
  std::string m = e.GetMsg();
  for (std::string_view tail : {" found at position", " at expression position", " at position"})
    if (auto at = m.find(tail); at != std::string::npos) {
      std::string rest = m.substr(at + tail.size());
      std::size_t digits = rest.find_first_not_of(" 0123456789");
      m = m.substr(0, at) + (digits == std::string::npos ? "" : rest.substr(digits));
    }
  while (!m.empty() && (m.back() == '.' || m.back() == ' ')) m.pop_back();
  return m;
}

}  // namespace

std::string Formula::where(std::size_t offset) const {
  return fmt::format("{}:{}:{}", file, line, column + static_cast<int>(offset));
}

std::optional<Domain> DomainNamed(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kDomainNames); ++i)
    if (kDomainNames[i] == name) return kDomains[i];
  return std::nullopt;
}
std::span<const std::string_view> DomainNames() {
  return kDomainNames;
}

/// One thread's compiled formulas: the variables they are bound to live here, at fixed addresses.
struct FormulaWarp::Evaluator {
  std::array<double, 4> u{};
  std::array<double, 3> x{};
  std::vector<double> params, lets;
  mu::Parser map;  ///< "let1 = (...), ..., x, y[, z]": one Eval per sample
  std::unique_ptr<mu::Parser> pdf, inverse;

  explicit Evaluator(const FormulaWarp& w)
      : params(w.spec_.params.size()), lets(w.spec_.lets.size()) {
    const Spec& s = w.spec_;
    std::string text;
    for (std::size_t i = 0; i < s.lets.size(); ++i)
      text += fmt::format("{} = ({}), ", s.lets[i].name, s.lets[i].formula.text);
    for (std::size_t i = 0; i < s.sample.size(); ++i)
      text += fmt::format("{}({})", i ? ", " : "", s.sample[i].text);
    Bind(map, w, true);
    map.SetExpr(text);
    if (s.pdf) {
      pdf = std::make_unique<mu::Parser>();
      Bind(*pdf, w, false);
      pdf->SetExpr(s.pdf->text);
    }
    if (!s.inverse.empty()) {
      inverse = std::make_unique<mu::Parser>();
      Bind(*inverse, w, false);
      std::string inv;
      for (std::size_t i = 0; i < s.inverse.size(); ++i)
        inv += fmt::format("{}({})", i ? ", " : "", s.inverse[i].text);
      inverse->SetExpr(inv);
    }
  }

  /// The names a formula may read: the map's u1..u4 and lets, or the pdf's x, y, z; parameters.
  void Bind(mu::Parser& p, const FormulaWarp& w, bool map_side) {
    DefineFunctions(p);
    const Spec& s = w.spec_;
    for (std::size_t i = 0; i < s.params.size(); ++i) p.DefineVar(s.params[i].name, &params[i]);
    if (map_side) {
      for (std::size_t i = 0; i < 4; ++i) p.DefineVar(std::string(kUniforms[i]), &u[i]);
      for (std::size_t i = 0; i < s.lets.size(); ++i) p.DefineVar(s.lets[i].name, &lets[i]);
    } else {
      for (std::size_t i = 0; i < 3; ++i) p.DefineVar(std::string(kCoordinates[i]), &x[i]);
    }
  }

  void Load(const WarpParams& p) {
    for (std::size_t i = 0; i < params.size(); ++i) params[i] = p.scalar(static_cast<int>(i));
  }

  /// Every let, then every sample coordinate, at u.
  const double* Map(std::span<const double> in, int dimension, const WarpParams& p, int& n) {
    for (int i = 0; i < dimension; ++i) u[i] = in[i];
    Load(p);
    return map.Eval(n);
  }
};

FormulaWarp::FormulaWarp(Spec spec) : spec_(std::move(spec)), id_(g_next_id++) {}
FormulaWarp::~FormulaWarp() = default;

FormulaWarp::Evaluator& FormulaWarp::evaluator() const {
  auto& evaluators = PerThread<std::unordered_map<std::uint64_t, std::unique_ptr<Evaluator>>,
                               struct EvaluatorScratch>();
  std::unique_ptr<Evaluator>& e = evaluators[id_];
  if (!e) {
    // A page that reloads its scene makes new warps; the old ones' parsers go
    if (evaluators.size() > 64) {
      std::erase_if(evaluators, [&](const auto& kv) { return kv.first != id_; });
    }
    e = std::make_unique<Evaluator>(*this);
  }
  return *e;
}

std::shared_ptr<const FormulaWarp> FormulaWarp::Compile(Spec spec) {
  const std::string name = spec.name;
  auto fail = [&](const std::string& where, const std::string& what, const std::string& message) {
    throw UserError(fmt::format("{}: {} of warp \"{}\": {}", where, what, name, message));
  };
  const int coordinates = DomainDimension(spec.domain);
  if (static_cast<int>(spec.sample.size()) != coordinates)
    throw UserError(fmt::format(
        "{}: warp \"{}\" samples the {}, whose points have {} coordinates, so sample needs {} "
        "formulas, not {}",
        spec.where, name, DomainName(spec.domain), coordinates, coordinates, spec.sample.size()));
  if (spec.lets.size() > kMaxBindings)
    throw UserError(fmt::format("{}: warp \"{}\" has {} let bindings; at most {}", spec.where, name,
                                spec.lets.size(), kMaxBindings));
  if (spec.params.size() > static_cast<std::size_t>(WarpParams::kMaxScalars))
    throw UserError(fmt::format("{}: warp \"{}\" has {} parameters; at most {}", spec.where, name,
                                spec.params.size(), WarpParams::kMaxScalars));

  // Names: a parameter or a let may not take a name the formulas already give a meaning
  std::vector<std::string_view> taken;
  // (and muparser's own constants, which it defines in every parser and will not see redefined)
  static constexpr std::string_view kParserConstants[] = {"_pi", "_e"};
  for (auto list : {std::span<const std::string_view>(kUniforms),
                    std::span<const std::string_view>(kCoordinates), FunctionNames(),
                    ConstantNames(), std::span<const std::string_view>(kParserConstants)})
    taken.insert(taken.end(), list.begin(), list.end());
  auto claim = [&](const std::string& n, const std::string& where, const char* kind) {
    // (muparser refuses names above 100 characters, by an exception of its own)
    if (n.size() > kMaxNameBytes)
      throw UserError(
          fmt::format("{}: {} name \"{}...\" of warp \"{}\" is {} characters long; at most {}",
                      where, kind, n.substr(0, 16), name, n.size(), kMaxNameBytes));
    if (!IsIdentifier(n))
      throw UserError(
          fmt::format("{}: {} name \"{}\" of warp \"{}\" is not a name (letters, digits "
                      "and _, not starting with a digit)",
                      where, kind, n, name));
    if (std::find(taken.begin(), taken.end(), n) != taken.end())
      throw UserError(
          fmt::format("{}: {} \"{}\" of warp \"{}\" reuses a name the formulas already "
                      "have (u1..u4, x, y, z, functions, constants, parameters and "
                      "earlier lets are taken)",
                      where, kind, n, name));
    taken.push_back(n);
  };
  for (const Parameter& p : spec.params) claim(p.name, p.where, "parameter");
  for (const Binding& b : spec.lets) claim(b.name, b.formula.where(), "let");

  auto warp = std::shared_ptr<FormulaWarp>(new FormulaWarp(std::move(spec)));
  const Spec& s = warp->spec_;
  std::vector<Role> roles;
  for (std::size_t i = 0; i < s.lets.size(); ++i)
    roles.push_back({fmt::format("let \"{}\"", s.lets[i].name), &s.lets[i].formula, true, i});
  for (std::size_t i = 0; i < s.sample.size(); ++i)
    roles.push_back({fmt::format("sample {}", kCoordinates[i]), &s.sample[i], true, s.lets.size()});
  if (s.pdf) roles.push_back({"pdf", &*s.pdf, false, 0});
  for (std::size_t i = 0; i < s.inverse.size(); ++i)
    roles.push_back({fmt::format("inverse u{}", i + 1), &s.inverse[i], false, 0});

  // Each formula alone, in a parser of the names it may read, so its mistakes have positions.
  // Setting up the whole map can still fail where no single formula does (muparser takes at
  // most 20000 characters in all): its own exception, not a std::exception, made a message here
  std::optional<Evaluator> scratch_storage;
  try {
    scratch_storage.emplace(*warp);
  } catch (const mu::ParserError& e) {
    throw UserError(
        fmt::format("{}: warp \"{}\": its formulas together are refused by the parser: {}", s.where,
                    name, e.GetMsg()));
  }
  Evaluator& scratch = *scratch_storage;
  int highest_u = 0;
  for (const Role& r : roles) {
    const Formula& f = *r.formula;
    if (f.text.size() > kMaxFormulaBytes)
      fail(
          f.where(), r.what,
          fmt::format("the formula is {} bytes long; at most {}", f.text.size(), kMaxFormulaBytes));
    if (f.text.find_first_not_of(" \t") == std::string::npos)
      fail(f.where(), r.what, "the formula is empty");
    mu::Parser checker;
    scratch.Bind(checker, *warp, r.reads_u);
    std::vector<std::string_view> known;
    for (auto list : {FunctionNames(), ConstantNames()})
      known.insert(known.end(), list.begin(), list.end());
    for (const Parameter& p : s.params) known.push_back(p.name);
    if (r.reads_u) {
      known.insert(known.end(), std::begin(kUniforms), std::end(kUniforms));
      for (std::size_t i = 0; i < r.lets_before; ++i) known.push_back(s.lets[i].name);
    } else {
      known.insert(known.end(), std::begin(kCoordinates), std::end(kCoordinates));
    }
    mu::varmap_type used;
    int values = 1;
    try {
      checker.SetExpr(f.text);
      used = checker.GetUsedVar();
      // muparser reads "a, b" as a list of two values, which in the whole map would shift the
      // formulas after it (and "u3, b" failed only when evaluated, by its own exception)
      checker.Eval(values);
    } catch (const mu::Parser::exception_type& e) {
      std::size_t at =
          std::min<std::size_t>(static_cast<std::size_t>(std::max(0, e.GetPos())), f.text.size());
      if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN) {
        std::string token = e.GetToken();
        std::string hint = DidYouMean(token, known);
        bool other_side =
            r.reads_u ? std::find(std::begin(kCoordinates), std::end(kCoordinates), token) !=
                            std::end(kCoordinates)
                      : token.size() == 2 && token[0] == 'u' && token[1] >= '1' && token[1] <= '4';
        if (other_side)
          hint = r.reads_u ? "; the map's formulas read u1..u4, the lets and the parameters"
                           : "; a pdf or an inverse reads x, y, z and the parameters";
        fail(f.where(at), r.what, fmt::format("unknown name \"{}\"{}", token, hint));
      }
      // "coss(x)": muparser reads an unknown function as a name, then trips on its parenthesis
      if (at < f.text.size() && f.text[at] == '(') {
        std::size_t end = at;
        while (end > 0 && f.text[end - 1] == ' ') --end;
        std::size_t begin = end;
        while (begin > 0 && (std::isalnum(static_cast<unsigned char>(f.text[begin - 1])) ||
                             f.text[begin - 1] == '_'))
          --begin;
        std::string name = f.text.substr(begin, end - begin);
        if (!name.empty() && std::find(FunctionNames().begin(), FunctionNames().end(), name) ==
                                 FunctionNames().end())
          fail(f.where(begin), r.what,
               fmt::format("unknown function \"{}\"{}", name, DidYouMean(name, FunctionNames())));
      }
      fail(f.where(at), r.what, ParserMessage(e));
    }
    if (values != 1) {
      std::size_t comma = 0;  // the first comma outside parentheses
      for (int depth = 0; comma < f.text.size(); ++comma) {
        const char c = f.text[comma];
        if (c == '(') ++depth;
        if (c == ')') --depth;
        if (c == ',' && depth <= 0) break;
      }
      fail(f.where(comma < f.text.size() ? comma : 0), r.what,
           fmt::format("is {} values separated by commas; a formula is one value (each of a "
                       "warp's coordinates has a formula of its own in the list)",
                       values));
    }
    // muparser lists the names it does not know among the used ones: each is checked here
    for (const auto& [var, address] : used) {
      std::size_t found = FindName(f.text, var);
      const std::string at = f.where(found == std::string::npos ? 0 : found);
      for (std::size_t i = r.lets_before; r.reads_u && i < s.lets.size(); ++i)
        if (var == s.lets[i].name)
          fail(at, r.what,
               fmt::format("reads \"{}\" before its let (lets are bound in order, each from the "
                           "ones before it)",
                           var));
      if (std::find(known.begin(), known.end(), var) == known.end()) {
        bool other_side = r.reads_u ? std::find(std::begin(kCoordinates), std::end(kCoordinates),
                                                var) != std::end(kCoordinates)
                                    : std::find(std::begin(kUniforms), std::end(kUniforms), var) !=
                                          std::end(kUniforms);
        fail(at, r.what,
             fmt::format(
                 "unknown name \"{}\"{}", var,
                 other_side
                     ? (r.reads_u ? "; the map's formulas read u1..u4, the lets and the parameters"
                                  : "; a pdf or an inverse reads x, y, z and the parameters")
                     : DidYouMean(var, known)));
      }
      if (r.reads_u)
        for (int k = 0; k < 4; ++k)
          if (var == kUniforms[k]) highest_u = std::max(highest_u, k + 1);
    }
  }
  warp->dimension_ = std::max(2, highest_u);
  if (!s.inverse.empty() && static_cast<int>(s.inverse.size()) != warp->dimension_)
    throw UserError(fmt::format(
        "{}: warp \"{}\" reads {} uniforms, so its inverse needs {} formulas (u1..u{}), not {}",
        s.inverse.front().where(), name, warp->dimension_, warp->dimension_, warp->dimension_,
        s.inverse.size()));

  for (const Parameter& p : s.params) {
    ParamSpec spec{p.name, false, p.min, p.max, false, false, "", {p.value, 0, 0}};
    if (std::isfinite(p.min) && std::isfinite(p.max) && p.max - p.min < 1e6)
      spec.slider_min = p.min, spec.slider_max = p.max;
    warp->param_specs_.push_back(spec);
  }
  std::string coordinates_text;
  for (std::size_t i = 0; i < s.sample.size(); ++i)
    coordinates_text += fmt::format("{}{}", i ? ", " : "", s.sample[i].text);
  // Every formula, so two versions of a warp never share a description (serve caches by it)
  std::string lets_text, inverse_text;
  for (const Binding& b : s.lets) lets_text += fmt::format("{} = {}; ", b.name, b.formula.text);
  for (const Formula& f : s.inverse)
    inverse_text += fmt::format("{}{}", inverse_text.empty() ? "" : ", ", f.text);
  warp->description_ = fmt::format("the scene's own: {}({}) = ({}); pdf {}; inverse ({})",
                                   lets_text, coordinates == 2 ? "x, y" : "x, y, z",
                                   coordinates_text, s.pdf ? s.pdf->text : "none", inverse_text);
  return warp;
}

Vec3 FormulaWarp::sample(std::span<const double> u, const WarpParams& params) const {
  int n = 0;
  const double* v = evaluator().Map(u, dimension_, params, n) + spec_.lets.size();
  return {v[0], v[1], spec_.sample.size() == 3 ? v[2] : 0.0};
}

Vec3f FormulaWarp::sample(std::span<const float> u, const WarpParams& params) const {
  std::array<double, 4> ud{};
  for (int i = 0; i < dimension_; ++i) ud[i] = u[i];
  return Vec3f(sample(std::span<const double>(ud.data(), 4), params));
}

double FormulaWarp::pdf(const Vec3& x, const WarpParams& params) const {
  Evaluator& e = evaluator();
  if (!e.pdf) return std::nan("");
  e.x = {x.x, x.y, x.z};
  e.Load(params);
  return e.pdf->Eval();
}

std::optional<std::array<double, 4>> FormulaWarp::invert(const Vec3& x,
                                                         const WarpParams& params) const {
  Evaluator& e = evaluator();
  if (!e.inverse) return std::nullopt;
  e.x = {x.x, x.y, x.z};
  e.Load(params);
  int n = 0;
  const double* v = e.inverse->Eval(n);
  std::array<double, 4> u{0, 0, 0, 0};
  for (int i = 0; i < std::min(n, 4); ++i) u[i] = v[i];
  return u;
}

namespace {

/// Why x is not a point of the domain, or "" when it is (within rounding).
std::string OutsideDomain(Domain d, const Vec3& x) {
  constexpr double kTol = 1e-6;
  switch (d) {
    case Domain::Hemisphere:
      if (x.z < -kTol)
        return fmt::format("({}, {}, {}) is below the horizon (z < 0)", x.x, x.y, x.z);
      [[fallthrough]];
    case Domain::Sphere:
      if (std::abs(glm::length(x) - 1) > kTol)
        return fmt::format("({}, {}, {}) is not of unit length (|x| = {})", x.x, x.y, x.z,
                           glm::length(x));
      return {};
    case Domain::Disk:
      if (x.x * x.x + x.y * x.y > 1 + kTol)
        return fmt::format("({}, {}) lies outside the unit disk", x.x, x.y);
      return {};
    case Domain::Square:
    case Domain::Cube:
      for (int i = 0; i < DomainDimension(d); ++i)
        if (x[i] < -kTol || x[i] > 1 + kTol)
          return fmt::format("coordinate {} = {} lies outside [0, 1]", kCoordinates[i], x[i]);
      return {};
    case Domain::Strip:
      if (x.x < -kTol || x.x > 1 + kTol || x.y < -kTol)
        return fmt::format("({}, {}) lies outside the strip [0,1) x [0, inf)", x.x, x.y);
      return {};
    default:
      return {};
  }
}

std::string_view NotFinite(double v) {
  return std::isnan(v) ? "NaN" : v > 0 ? "infinite" : "-infinite";
}

std::string UText(std::span<const double> u, int d) {
  std::string s;
  for (int i = 0; i < d; ++i) s += fmt::format("{}{:.17g}", i ? ", " : "", u[i]);
  return "(" + s + ")";
}

}  // namespace

std::string FormulaWarp::validate(const WarpParams& params) const {
  if (std::string problem = ValidateParamRanges(param_specs_, params); !problem.empty())
    return problem;
  // A grid of u with 0 and the largest double below 1 on every axis
  const int d = dimension_;
  const int n = d == 2 ? 17 : d == 3 ? 9 : 5;
  std::array<double, 4> u{};
  std::array<int, 4> i{};
  Evaluator& e = evaluator();
  for (;;) {
    for (int k = 0; k < d; ++k)
      u[k] = i[k] == n - 1 ? OneMinusEpsilon<double> : double(i[k]) / (n - 1);
    int count = 0;
    const double* v = nullptr;
    // (each formula was evaluated alone when compiled; anything muparser still throws here, its
    // own exception type, is the warp's mistake, not a crash)
    try {
      v = e.Map(u, d, params, count);
    } catch (const mu::ParserError& error) {
      return fmt::format("its formulas are refused by the parser when evaluated: {}",
                         error.GetMsg());
    }
    const double* x = v + spec_.lets.size();
    for (std::size_t c = 0; c < spec_.sample.size(); ++c) {
      if (std::isfinite(x[c])) continue;
      std::string why;
      for (std::size_t l = 0; l < spec_.lets.size(); ++l)
        if (!std::isfinite(v[l])) {
          why = fmt::format("; let {} = {} is {} there ({})", spec_.lets[l].name,
                            spec_.lets[l].formula.text, NotFinite(v[l]),
                            spec_.lets[l].formula.where());
          break;
        }
      return fmt::format(
          "sample {} = {} ({}) is {} at u = {}{} (a division by zero, or a root or "
          "log of a negative?)",
          kCoordinates[c], spec_.sample[c].text, spec_.sample[c].where(), NotFinite(x[c]),
          UText(u, d), why);
    }
    Vec3 p(x[0], x[1], spec_.sample.size() == 3 ? x[2] : 0.0);
    if (std::string out = OutsideDomain(spec_.domain, p); !out.empty())
      return fmt::format("the sample at u = {} is not on the {}: {}", UText(u, d),
                         DomainName(spec_.domain), out);
    int k = 0;
    while (k < d && ++i[k] == n) i[k++] = 0;
    if (k == d) break;
  }
  return {};
}

}  // namespace warpreel::formula
