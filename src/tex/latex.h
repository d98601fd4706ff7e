#pragma once
// The LaTeX side of typesetting: the document that sets each formula on a page of its own, and
// what TeX's log says about it (each box's size, the first error and where it happened).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace warpreel::tex {

/// The document before its formulas: part of the cache's key, since a change in it changes
/// every formula's outline.
extern const std::string_view kPreamble;

/// The document: kPreamble, then formula k (0-based) on line FormulaLine(k) as page k + 1, its
/// line breaks turned into spaces so that TeX's "l.N" names one formula.
std::string Document(const std::vector<std::string>& formulas);
int FormulaLine(int k);

/// A box's size in TeX points, as the document writes it to the log for each page.
struct BoxSize {
  double width = 0, height = 0, depth = 0;
};

/// The size of each of count boxes, or nullopt for any the log does not give. A formula that
/// writes the same kind of line itself can mislead only the layout of its own scene.
std::vector<std::optional<BoxSize>> ReadBoxSizes(std::string_view log, int count);

/// TeX's first error: its message line ("Undefined control sequence"), the formula it stopped
/// in (-1 when it cannot tell) and what TeX shows it was reading there: the token (`\thetaa`)
/// or the part of the formula read so far (`a_1_`), "" when the log does not show it.
struct TexError {
  std::string message;
  int formula = -1;
  std::string context;
};
std::optional<TexError> ReadFirstError(std::string_view log, int count);

}  // namespace warpreel::tex
