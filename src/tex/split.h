#pragma once
// A label's text and math: the parts between unescaped dollars are TeX math, `\$` is a dollar
// sign (interface: "Math in labels").
#include <string>
#include <string_view>
#include <vector>

namespace warpreel::tex {

struct Segment {
  bool math = false;
  std::string text;    ///< plain text with `\$` as `$`, or the formula between the dollars
  std::size_t offset;  ///< byte offset of the segment's first character in the label
  friend bool operator==(const Segment&, const Segment&) = default;
};

/// The segments of text in order, empty ones left out. Throws UserError (without a position:
/// the caller knows where the label is written) for a `$` that is never closed.
std::vector<Segment> SplitMath(std::string_view label);

/// Whether the label has a dollar or `\$` at all, so needs SplitMath to be shown as meant.
bool HasMathSyntax(std::string_view label);

}  // namespace warpreel::tex
