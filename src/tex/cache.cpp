#include "tex/cache.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace warpreel::tex {
namespace {

void AppendNumber(std::string& out, double v) {
  char digits[32];
  out.append(digits, std::to_chars(digits, digits + sizeof digits, v).ptr);
}

struct Reader {
  std::string_view s;
  bool ok = true;
  std::string_view word() {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\n')) s.remove_prefix(1);
    std::size_t n = 0;
    while (n < s.size() && s[n] != ' ' && s[n] != '\n') ++n;
    std::string_view w = s.substr(0, n);
    s.remove_prefix(n);
    if (w.empty()) ok = false;
    return w;
  }
  double number() {
    const std::string_view w = word();
    double v = 0;
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || end != w.data() + w.size()) ok = false;
    return v;
  }
  Vec2 point() {
    const double x = number();
    return {x, number()};
  }
};

}  // namespace

std::string HashHex(std::string_view bytes) {
  using u128 = unsigned __int128;
  const u128 prime = (u128(1) << 88) + 0x13b;
  u128 h = (u128(0x6c62272e07bb0142ULL) << 64) | 0x62b821756295c58dULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= prime;
  }
  return fmt::format("{:016x}{:016x}", static_cast<unsigned long long>(h >> 64),
                     static_cast<unsigned long long>(h));
}

std::string DefaultCacheFolder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg == '/')
    return std::string(xdg) + "/warpreel/tex";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.cache/warpreel/tex";
  return "";
}

std::string SerializeFormula(const Formula& f) {
  std::string out(kEntryVersion);
  AppendNumber(out, f.advance), out += ' ';
  AppendNumber(out, f.height), out += ' ';
  AppendNumber(out, f.depth), out += '\n';
  for (const Path& path : f.outlines) {
    out += "P\n";
    std::size_t k = 0;
    for (Path::Verb verb : path.verbs) {
      const int n = verb == Path::Verb::Cubic ? 3 : verb == Path::Verb::Close ? 0 : 1;
      out += "MLCZ"[static_cast<int>(verb)];
      for (int i = 0; i < n; ++i, ++k) {
        out += ' ';
        AppendNumber(out, path.points[k].x), out += ' ';
        AppendNumber(out, path.points[k].y);
      }
      out += '\n';
    }
  }
  out += "E\n";
  return out;
}

std::optional<Formula> DeserializeFormula(std::string_view bytes) {
  if (!bytes.starts_with(kEntryVersion)) return std::nullopt;
  Reader r{bytes.substr(kEntryVersion.size())};
  Formula f;
  f.advance = r.number(), f.height = r.number(), f.depth = r.number();
  while (r.ok) {
    const std::string_view w = r.word();
    if (w == "E")
      return r.s.find_first_not_of(" \n") == std::string_view::npos ? std::optional(f)
                                                                    : std::nullopt;
    if (w == "P")
      f.outlines.emplace_back();
    else if (f.outlines.empty())
      return std::nullopt;
    else if (w == "M")
      f.outlines.back().move_to(r.point());
    else if (w == "L")
      f.outlines.back().line_to(r.point());
    else if (w == "C") {
      const Vec2 c1 = r.point(), c2 = r.point();
      f.outlines.back().cubic_to(c1, c2, r.point());
    } else if (w == "Z")
      f.outlines.back().close();
    else
      return std::nullopt;
  }
  return std::nullopt;  // cut short: a half-written file is never read as a formula
}

std::optional<Formula> FormulaCache::load(const std::string& key) const {
  const std::optional<std::string> bytes = load_note(key);
  return bytes ? DeserializeFormula(*bytes) : std::nullopt;
}

void FormulaCache::store(const std::string& key, const Formula& formula) const {
  write(key, SerializeFormula(formula));
}

std::optional<std::string> FormulaCache::load_note(const std::string& name) const {
  if (folder_.empty()) return std::nullopt;
  std::ifstream in(folder_ + "/" + name, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void FormulaCache::store_note(const std::string& name, const std::string& text) const {
  write(name, text);
}

void FormulaCache::write(const std::string& name, const std::string& bytes) const {
  if (folder_.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(folder_, ec);
  // A name of this process and write alone: two writers of one entry never share a temporary
  static std::atomic<unsigned> writes{0};
  const std::string temp = fmt::format("{}/.{}.{}.{}.tmp", folder_, name, getpid(), writes++);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return;
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(temp, ec);
      return;
    }
  }
  std::filesystem::rename(temp, folder_ + "/" + name, ec);
  if (ec) std::filesystem::remove(temp, ec);
}

}  // namespace warpreel::tex
