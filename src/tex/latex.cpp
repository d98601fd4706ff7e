#include "tex/latex.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>

namespace warpreel::tex {
namespace {

constexpr std::string_view kBoxTag = "warpreel-box:";

// Each page is the formula's box as TeX set it, shipped out alone: the page's origin is the
// box's top left, so its baseline lies the box's height below. The size goes to the log only.
constexpr std::string_view kPreambleText =
    "\\documentclass{article}\n"
    "\\usepackage{amsmath,amssymb}\n"
    "\\pagestyle{empty}\n"
    "\\newbox\\warpreelbox\n"
    "\\def\\warpreelpage#1#2{\\setbox\\warpreelbox\\hbox{$#2$}%\n"
    "\\immediate\\write-1{warpreel-box:#1:\\the\\wd\\warpreelbox:\\the\\ht\\warpreelbox:"
    "\\the\\dp\\warpreelbox}%\n"
    "\\shipout\\box\\warpreelbox}\n"
    "\\begin{document}\n";

constexpr int kPreambleLines =
    static_cast<int>(std::count(kPreambleText.begin(), kPreambleText.end(), '\n'));

double Points(std::string_view s) {  // "8.51662pt"
  double v = 0;
  if (s.ends_with("pt")) s.remove_suffix(2);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size() ? v : -1;
}

std::vector<std::string_view> Lines(std::string_view text) {
  std::vector<std::string_view> lines;
  while (!text.empty()) {
    const std::size_t n = text.find('\n');
    std::string_view line = text.substr(0, n);
    if (line.ends_with('\r')) line.remove_suffix(1);
    lines.push_back(line);
    if (n == std::string_view::npos) break;
    text.remove_prefix(n + 1);
  }
  return lines;
}

int Integer(std::string_view s) {
  int v = -1;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() ? v : -1;
}

}  // namespace

const std::string_view kPreamble = kPreambleText;

int FormulaLine(int k) {
  return kPreambleLines + 1 + k;
}

std::string Document(const std::vector<std::string>& formulas) {
  std::string doc(kPreamble);
  for (std::size_t k = 0; k < formulas.size(); ++k) {
    std::string one = formulas[k];
    std::replace(one.begin(), one.end(), '\n', ' ');
    std::replace(one.begin(), one.end(), '\r', ' ');
    doc += fmt::format("\\warpreelpage{{{}}}{{{}}}\n", k + 1, one);
  }
  doc += "\\end{document}\n";
  return doc;
}

std::vector<std::optional<BoxSize>> ReadBoxSizes(std::string_view log, int count) {
  std::vector<std::optional<BoxSize>> sizes(count);
  for (std::string_view line : Lines(log)) {
    if (!line.starts_with(kBoxTag)) continue;
    line.remove_prefix(kBoxTag.size());
    std::string_view fields[4];
    int n = 0;
    for (; n < 4 && !line.empty(); ++n) {
      const std::size_t colon = line.find(':');
      fields[n] = line.substr(0, colon);
      line = colon == std::string_view::npos ? std::string_view() : line.substr(colon + 1);
    }
    const int page = n == 4 ? Integer(fields[0]) : -1;
    const BoxSize size{Points(fields[1]), Points(fields[2]), Points(fields[3])};
    if (page >= 1 && page <= count && size.width >= 0 && size.height >= 0 && size.depth >= 0)
      sizes[page - 1] = size;
  }
  return sizes;
}

std::optional<TexError> ReadFirstError(std::string_view log, int count) {
  const std::vector<std::string_view> lines = Lines(log);
  TexError error;
  std::size_t at = lines.size();
  int last_box = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].starts_with(kBoxTag)) {
      last_box = std::max(last_box, Integer(lines[i].substr(kBoxTag.size())));
    } else if (lines[i].starts_with("! ")) {
      at = i;
      break;
    }
  }
  if (at == lines.size()) return std::nullopt;
  std::string_view message = lines[at].substr(2);
  if (message.ends_with('.')) message.remove_suffix(1);
  error.message = std::string(message.substr(0, 200));
  // Without a line of its own, the error is in the formula after the last one set
  if (last_box < count) error.formula = last_box;
  // TeX's context: "<recently read> \thetaa" or "<argument> a_1_" (a token to be read again on
  // the line below), then "l.12 \warpreelpage{3}{...": the line, so the formula
  for (std::size_t i = at + 1; i < lines.size() && i < at + 12; ++i) {
    const std::string_view line = lines[i];
    if (line.starts_with("<") && error.context.empty() && !line.starts_with("<*>")) {
      const std::size_t close = line.find("> ");
      std::string_view shown = close == std::string_view::npos ? "" : line.substr(close + 2);
      if (shown.find_first_not_of(' ') == std::string_view::npos && i + 1 < lines.size())
        shown = lines[i + 1];
      const std::size_t first = shown.find_first_not_of(' '), last = shown.find_last_not_of(' ');
      if (first != std::string_view::npos)
        error.context =
            std::string(shown.substr(first, std::min<std::size_t>(last - first + 1, 120)));
    }
    if (!line.starts_with("l.")) continue;
    const std::size_t space = line.find(' ');
    const int k = Integer(line.substr(2, space - 2)) - FormulaLine(0);
    if (k >= 0 && k < count) error.formula = k;
    break;
  }
  return error;
}

}  // namespace warpreel::tex
