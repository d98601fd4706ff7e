#include "math/names.h"

#include <algorithm>
#include <cctype>
#include <vector>

namespace warpreel {
namespace {

char Lower(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

bool ContainsIgnoringCase(std::string_view haystack, std::string_view needle) {
  auto equal = [](char a, char b) { return Lower(a) == Lower(b); };
  return std::search(haystack.begin(), haystack.end(), needle.begin(), needle.end(), equal) !=
         haystack.end();
}

/// `"a"`, `"a" or "b"`, `"a", "b" or "c"`.
std::string QuotedList(const std::vector<std::string_view>& names) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += '"';
    out += names[i];
    out += '"';
  }
  return out;
}

}  // namespace

int EditDistance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme suffice: the transposition looks two rows back.
  const size_t n = b.size();
  std::vector<int> before(n + 1), previous(n + 1), current(n + 1);
  for (size_t j = 0; j <= n; ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= n; ++j) {
      int cost = Lower(a[i - 1]) == Lower(b[j - 1]) ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && Lower(a[i - 1]) == Lower(b[j - 2]) &&
          Lower(a[i - 2]) == Lower(b[j - 1]))
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

std::string DidYouMean(std::string_view name, std::span<const std::string_view> candidates) {
  if (name.empty() || candidates.empty()) return {};
  const int threshold = std::max(2, static_cast<int>(name.size()) / 3);
  int best = threshold + 1;
  std::vector<std::string_view> closest;
  for (std::string_view candidate : candidates) {
    int d = EditDistance(name, candidate);
    if (d < best) {
      best = d;
      closest.clear();
    }
    if (d == best) closest.push_back(candidate);
  }
  if (closest.empty()) {
    for (std::string_view candidate : candidates)
      if (name.size() >= 2 && ContainsIgnoringCase(candidate, name)) closest.push_back(candidate);
  }
  if (closest.empty()) return {};
  constexpr size_t kMaxSuggestions = 4;
  if (closest.size() > kMaxSuggestions) closest.resize(kMaxSuggestions);
  return "; did you mean " + QuotedList(closest) + "?";
}

}  // namespace warpreel
