#pragma once
// The functions and constants a scene's formulas may call, on top of muparser's own operators:
// INTERFACE.md's list, with natural-log `log`, `erfinv` and `normal_icdf` from the project's own
// accurate inverse normal CDF (AS241), and `pi` and `e`.
#include <span>
#include <string_view>

namespace mu {
class Parser;
}

namespace warpreel::formula {

/// Defines every function and constant of INTERFACE.md on the parser.
void DefineFunctions(mu::Parser& parser);

/// Every function name a formula may call, for "did you mean" and for reserved-name checks.
std::span<const std::string_view> FunctionNames();

/// `pi` and `e`.
std::span<const std::string_view> ConstantNames();

}  // namespace warpreel::formula
