#pragma once
// A warp written in a scene file: its map as formulas of u1..u4 (with `let` bindings in order),
// its parameters, and optionally its pdf and its inverse as formulas of x, y, z. Evaluated by
// muparser, one compiled parser per thread, variables bound by pointer, so a keyframed parameter
// changes a value, never the expression. Compile() checks every formula and reports a mistake at
// the file:line:col of the character where the parser stopped.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "warps/warp.h"

namespace warpreel::formula {

/// One formula and where its first character is: file, line and column of the scene.
struct Formula {
  std::string text;
  std::string file;
  int line = 0, column = 0;
  /// "file:line:col" of the character `offset` bytes into the formula.
  std::string where(std::size_t offset = 0) const;
};

struct Binding {
  std::string name;
  Formula formula;  ///< the expression after `name =`
};

/// A scalar parameter of the warp, valid on [min, max].
struct Parameter {
  std::string name;
  double value = 0;
  double min = -1e300, max = 1e300;
  std::string where;  ///< of its declaration
};

struct Spec {
  std::string name;
  Domain domain = Domain::Square;
  std::vector<Parameter> params;
  std::vector<Binding> lets;     ///< in order: each may use the ones before it
  std::vector<Formula> sample;   ///< x, y[, z]: as many as the domain has coordinates
  std::optional<Formula> pdf;    ///< of x, y, z and the parameters, in the domain's measure
  std::vector<Formula> inverse;  ///< u1, u2[, u3] of x, y, z and the parameters
  std::string where;             ///< of the [[warp]] table
};

inline constexpr std::size_t kMaxFormulaBytes = 4096;
inline constexpr std::size_t kMaxBindings = 64;
/// The longest name of a parameter or a let.
inline constexpr std::size_t kMaxNameBytes = 64;

/// The domains a scene's warp may sample, by their scene names.
std::optional<Domain> DomainNamed(std::string_view name);
std::span<const std::string_view> DomainNames();

class FormulaWarp final : public Warp {
 public:
  /// Checks and compiles every formula of spec; throws UserError at the offending character.
  static std::shared_ptr<const FormulaWarp> Compile(Spec spec);
  ~FormulaWarp() override;

  std::string_view name() const override { return spec_.name; }
  std::string_view description() const override { return description_; }
  Domain domain() const override { return spec_.domain; }
  int dimension() const override { return dimension_; }
  std::span<const ParamSpec> params() const override { return param_specs_; }
  bool expected_to_fail_check() const override { return false; }
  std::vector<WarpParams> check_variants() const override { return {}; }
  bool has_pdf() const override { return spec_.pdf.has_value(); }

  Vec3 sample(std::span<const double> u, const WarpParams& params) const override;
  Vec3f sample(std::span<const float> u, const WarpParams& params) const override;
  /// NaN when the warp states no pdf (has_pdf() is false).
  double pdf(const Vec3& x, const WarpParams& params) const override;
  std::optional<std::array<double, 4>> invert(const Vec3& x,
                                              const WarpParams& params) const override;
  bool invertible() const override { return !spec_.inverse.empty(); }
  /// The ranges, then the map itself over a grid of u (0 and 1- included) at these parameters:
  /// a value that is NaN, infinite or outside the domain names the formula and the u.
  std::string validate(const WarpParams& params) const override;

  const Spec& spec() const { return spec_; }

 private:
  struct Evaluator;
  explicit FormulaWarp(Spec spec);
  /// This thread's compiled parsers for this warp.
  Evaluator& evaluator() const;

  Spec spec_;
  std::string description_;
  std::vector<ParamSpec> param_specs_;
  int dimension_ = 2;
  std::uint64_t id_;  ///< tells this thread's evaluators apart, never reused
};

}  // namespace warpreel::formula
