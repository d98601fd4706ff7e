#include "tex/split.h"

#include <fmt/format.h>

#include "math/error.h"

namespace warpreel::tex {

std::vector<Segment> SplitMath(std::string_view label) {
  std::vector<Segment> segments;
  Segment current{false, "", 0};
  std::size_t open = 0;  // where the unclosed formula's dollar is
  const auto flush = [&](std::size_t next) {
    if (!current.text.empty()) segments.push_back(current);
    current = Segment{!current.math, "", next};
  };
  for (std::size_t i = 0; i < label.size(); ++i) {
    const char c = label[i];
    if (c == '\\' && i + 1 < label.size() && label[i + 1] == '$') {
      // In math the escape stays for TeX, which reads \$ as a dollar sign too
      current.text += current.math ? "\\$" : "$";
      ++i;
    } else if (c == '$') {
      if (!current.math) open = i;
      flush(i + 1);
    } else {
      current.text += c;
    }
  }
  if (current.math)
    throw UserError(fmt::format(
        "the $ at character {} opens a formula that is never closed (write \\$ for a dollar sign)",
        open + 1));
  if (!current.text.empty()) segments.push_back(current);
  return segments;
}

bool HasMathSyntax(std::string_view label) {
  return label.find('$') != std::string_view::npos;
}

}  // namespace warpreel::tex
