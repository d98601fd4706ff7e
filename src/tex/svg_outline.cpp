#include "tex/svg_outline.h"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <map>
#include <string>
#include <vector>

#include "math/error.h"

namespace warpreel::tex {
namespace {

using Matrix =
    std::array<double, 6>;  // SVG's (a b c d e f): x' = a x + c y + e, y' = b x + d y + f

constexpr Matrix kIdentity{1, 0, 0, 1, 0, 0};

Matrix Multiply(const Matrix& m, const Matrix& n) {  // m after n
  return {m[0] * n[0] + m[2] * n[1],        m[1] * n[0] + m[3] * n[1],
          m[0] * n[2] + m[2] * n[3],        m[1] * n[2] + m[3] * n[3],
          m[0] * n[4] + m[2] * n[5] + m[4], m[1] * n[4] + m[3] * n[5] + m[5]};
}

Vec2 Apply(const double* m, Vec2 p) {
  return {m[0] * p.x + m[2] * p.y + m[4], m[1] * p.x + m[3] * p.y + m[5]};
}

[[noreturn]] void Unexpected(std::string_view what) {
  throw UserError(fmt::format("dvisvgm wrote SVG warpreel does not read: {}", what));
}

/// Reads numbers separated by spaces, commas or nothing ("2.3-4.4.5" is 2.3, -4.4, .5).
struct NumberReader {
  std::string_view s;
  std::size_t i = 0;

  void skip() {
    while (i < s.size() &&
           (s[i] == ' ' || s[i] == ',' || s[i] == '\n' || s[i] == '\t' || s[i] == '\r'))
      ++i;
  }
  bool at_number() {
    skip();
    return i < s.size() &&
           (s[i] == '-' || s[i] == '+' || s[i] == '.' || (s[i] >= '0' && s[i] <= '9'));
  }
  double number() {
    if (!at_number()) Unexpected(fmt::format("a number expected in \"{}\"", s.substr(0, 80)));
    if (s[i] == '+') ++i;  // from_chars takes no plus sign
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data() + i, s.data() + s.size(), v);
    if (ec != std::errc()) Unexpected(fmt::format("a bad number in \"{}\"", s.substr(0, 80)));
    i = static_cast<std::size_t>(end - s.data());
    return v;
  }
};

/// transform="translate(..) scale(..) matrix(..)", composed left to right as SVG does.
Matrix ParseTransform(std::string_view t) {
  Matrix m = kIdentity;
  std::size_t i = 0;
  while (i < t.size()) {
    while (i < t.size() && (t[i] == ' ' || t[i] == ',')) ++i;
    if (i >= t.size()) break;
    const std::size_t open = t.find('(', i), close = t.find(')', i);
    if (open == std::string_view::npos || close == std::string_view::npos || close < open)
      Unexpected(fmt::format("transform \"{}\"", t));
    const std::string_view name = t.substr(i, open - i);
    NumberReader r{t.substr(open + 1, close - open - 1)};
    std::vector<double> v;
    while (r.at_number()) v.push_back(r.number());
    Matrix n;
    if (name == "matrix" && v.size() == 6)
      n = {v[0], v[1], v[2], v[3], v[4], v[5]};
    else if (name == "translate" && (v.size() == 1 || v.size() == 2))
      n = {1, 0, 0, 1, v[0], v.size() == 2 ? v[1] : 0};
    else if (name == "scale" && (v.size() == 1 || v.size() == 2))
      n = {v[0], 0, 0, v.size() == 2 ? v[1] : v[0], 0, 0};
    else
      Unexpected(fmt::format("transform \"{}\"", t));
    m = Multiply(m, n);
    i = close + 1;
  }
  return m;
}

struct Element {
  std::string_view name;
  std::map<std::string_view, std::string_view> attributes;
  bool closing = false, self_closing = false;
};

/// The next tag at or after i (comments, declarations and text skipped); false at the end.
bool NextElement(std::string_view svg, std::size_t& i, Element& e) {
  while (true) {
    i = svg.find('<', i);
    if (i == std::string_view::npos) return false;
    if (svg.substr(i, 4) == "<!--") {
      const std::size_t end = svg.find("-->", i);
      if (end == std::string_view::npos) Unexpected("an unclosed comment");
      i = end + 3;
      continue;
    }
    if (svg.substr(i, 2) == "<?" || svg.substr(i, 2) == "<!") {
      i = svg.find('>', i);
      if (i == std::string_view::npos) Unexpected("an unclosed declaration");
      continue;
    }
    break;
  }
  const std::size_t end = svg.find('>', i);
  if (end == std::string_view::npos) Unexpected("an unclosed tag");
  std::string_view tag = svg.substr(i + 1, end - i - 1);
  i = end + 1;
  e = Element{};
  if (!tag.empty() && tag.front() == '/') e.closing = true, tag.remove_prefix(1);
  if (!tag.empty() && tag.back() == '/') e.self_closing = true, tag.remove_suffix(1);
  std::size_t k = 0;
  while (k < tag.size() && tag[k] != ' ' && tag[k] != '\n') ++k;
  e.name = tag.substr(0, k);
  while (k < tag.size()) {
    while (k < tag.size() && (tag[k] == ' ' || tag[k] == '\n' || tag[k] == '\t')) ++k;
    const std::size_t eq = tag.find('=', k);
    if (k >= tag.size() || eq == std::string_view::npos || eq + 1 >= tag.size()) break;
    const char quote = tag[eq + 1];
    const std::size_t close = tag.find(quote, eq + 2);
    if ((quote != '\'' && quote != '"') || close == std::string_view::npos)
      Unexpected(fmt::format("the attributes of <{}>", e.name));
    e.attributes[tag.substr(k, eq - k)] = tag.substr(eq + 2, close - eq - 2);
    k = close + 1;
  }
  return true;
}

double NumberAttribute(const Element& e, std::string_view name) {
  const auto it = e.attributes.find(name);
  if (it == e.attributes.end()) return 0;
  NumberReader r{it->second};
  return r.number();
}

Matrix OwnTransform(const Element& e) {
  const auto it = e.attributes.find("transform");
  return it == e.attributes.end() ? kIdentity : ParseTransform(it->second);
}

}  // namespace

void AppendPathData(std::string_view d, const double m[6], Path& out) {
  NumberReader r{d};
  Vec2 current{0, 0}, start{0, 0}, last_control{0, 0};
  char command = 0, previous = 0;
  while (true) {
    r.skip();
    if (r.i >= d.size()) break;
    if (!r.at_number())
      command = d[r.i++];
    else if (command == 0)
      Unexpected(fmt::format("path data \"{}\"", d.substr(0, 80)));
    const bool relative = command >= 'a' && command <= 'z';
    const Vec2 base = relative ? current : Vec2{0, 0};
    const auto point = [&] {
      const double x = r.number();
      return base + Vec2{x, r.number()};
    };
    // A smooth curve's first control point mirrors the previous curve's last
    const auto mirrored = [&](const char* kinds) {
      const bool follows =
          previous && std::string_view(kinds).find(previous) != std::string_view::npos;
      return follows ? 2.0 * current - last_control : current;
    };
    switch (command) {
      case 'M':
      case 'm':
        current = start = point();
        out.move_to(Apply(m, current));
        command = relative ? 'l' : 'L';  // further pairs are lines
        break;
      case 'L':
      case 'l':
        current = point();
        out.line_to(Apply(m, current));
        break;
      case 'H':
      case 'h':
        current.x = (relative ? current.x : 0) + r.number();
        out.line_to(Apply(m, current));
        break;
      case 'V':
      case 'v':
        current.y = (relative ? current.y : 0) + r.number();
        out.line_to(Apply(m, current));
        break;
      case 'C':
      case 'c':
      case 'S':
      case 's': {
        const bool smooth = command == 'S' || command == 's';
        const Vec2 c1 = smooth ? mirrored("CcSs") : point();
        const Vec2 c2 = point(), p = point();
        out.cubic_to(Apply(m, c1), Apply(m, c2), Apply(m, p));
        last_control = c2, current = p;
        break;
      }
      case 'Q':
      case 'q':
      case 'T':
      case 't': {
        const bool smooth = command == 'T' || command == 't';
        const Vec2 q = smooth ? mirrored("QqTt") : point();
        const Vec2 p = point();
        // The cubic with the quadratic's curve: controls two thirds of the way to q
        out.cubic_to(Apply(m, current + 2.0 / 3.0 * (q - current)),
                     Apply(m, p + 2.0 / 3.0 * (q - p)), Apply(m, p));
        last_control = q, current = p;
        break;
      }
      case 'Z':
      case 'z':
        out.close();
        current = start;
        break;
      default:
        Unexpected(fmt::format("path command '{}'", command));
    }
    previous = command;
    if (command == 'Z' || command == 'z') command = 0;
  }
}

std::vector<Path> ParseDvisvgmPage(std::string_view svg) {
  std::map<std::string_view, std::string_view> glyphs;  // id -> d
  std::vector<Matrix> groups{kIdentity};
  // Elements in document order: a glyph's id and its placement, or an outline of its own
  struct Placed {
    std::string_view glyph;
    Matrix m;
    Path own;
  };
  std::vector<Placed> placed;
  int defs = 0;
  Element e;
  for (std::size_t i = 0; NextElement(svg, i, e);) {
    if (e.closing) {
      if (e.name == "g" && groups.size() > 1) groups.pop_back();
      if (e.name == "defs") --defs;
      continue;
    }
    const Matrix m = Multiply(groups.back(), OwnTransform(e));
    if (e.name == "defs") {
      if (!e.self_closing) ++defs;
    } else if (e.name == "g") {
      if (!e.self_closing) groups.push_back(m);
    } else if (e.name == "path") {
      const auto d = e.attributes.find("d");
      if (d == e.attributes.end()) continue;
      if (defs > 0) {
        glyphs[e.attributes["id"]] = d->second;
      } else {
        placed.push_back({"", m, {}});
        AppendPathData(d->second, m.data(), placed.back().own);
      }
    } else if (e.name == "use") {
      auto href = e.attributes.find("xlink:href");
      if (href == e.attributes.end()) href = e.attributes.find("href");
      if (href == e.attributes.end() || href->second.empty() || href->second[0] != '#')
        Unexpected("a <use> without a local href");
      const Matrix at = Multiply(m, {1, 0, 0, 1, NumberAttribute(e, "x"), NumberAttribute(e, "y")});
      placed.push_back({href->second.substr(1), at, {}});
    } else if (e.name == "rect") {
      const double x = NumberAttribute(e, "x"), y = NumberAttribute(e, "y");
      const double w = NumberAttribute(e, "width"), h = NumberAttribute(e, "height");
      Path rect;
      rect.move_to(Apply(m.data(), {x, y}));
      rect.line_to(Apply(m.data(), {x + w, y}));
      rect.line_to(Apply(m.data(), {x + w, y + h}));
      rect.line_to(Apply(m.data(), {x, y + h}));
      rect.close();
      placed.push_back({"", m, std::move(rect)});
    } else if (e.name != "svg" && e.name != "title" && e.name != "desc") {
      Unexpected(fmt::format("the element <{}>", e.name));
    }
  }
  std::vector<Path> page;
  for (Placed& p : placed) {
    if (p.glyph.empty()) {
      if (!p.own.empty()) page.push_back(std::move(p.own));
      continue;
    }
    const auto glyph = glyphs.find(p.glyph);
    if (glyph == glyphs.end()) Unexpected(fmt::format("<use> of an undefined #{}", p.glyph));
    Path outline;
    AppendPathData(glyph->second, p.m.data(), outline);
    if (!outline.empty()) page.push_back(std::move(outline));
  }
  return page;
}

}  // namespace warpreel::tex
