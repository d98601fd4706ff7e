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

/// The words of a name: its runs of letters and digits ("uniform_disk_concentric": three).
std::vector<std::string_view> WordsOf(std::string_view name) {
  std::vector<std::string_view> words;
  size_t begin = 0;
  for (size_t i = 0; i <= name.size(); ++i)
    if (i == name.size() || !std::isalnum(static_cast<unsigned char>(name[i]))) {
      if (i > begin) words.push_back(name.substr(begin, i - begin));
      begin = i + 1;
    }
  return words;
}

/// The candidate's words left over once each of the name's words is matched to a word of its
/// own, in any order (a word of five letters or more may be one edit off), or -1 if some word
/// of the name has no match.
int WordsLeftOver(const std::vector<std::string_view>& name,
                  std::vector<std::string_view> candidate) {
  for (std::string_view word : name) {
    const int slack = word.size() >= 5 ? 1 : 0;
    auto match = std::find_if(candidate.begin(), candidate.end(), [&](std::string_view other) {
      return EditDistance(word, other) <= slack;
    });
    if (match == candidate.end()) return -1;
    candidate.erase(match);
  }
  return static_cast<int>(candidate.size());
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
  // The right words in another order, or some of them ("concentric_disk",
  // "hemisphere_cosine"): the candidates with the fewest words besides
  if (closest.empty()) {
    const std::vector<std::string_view> words = WordsOf(name);
    int fewest = -1;
    for (std::string_view candidate : candidates) {
      if (words.size() < 2) break;
      const int left = WordsLeftOver(words, WordsOf(candidate));
      if (left < 0 || (fewest >= 0 && left > fewest)) continue;
      if (left < fewest || fewest < 0) closest.clear();
      fewest = left;
      closest.push_back(candidate);
    }
  }
  if (closest.empty()) return {};
  constexpr size_t kMaxSuggestions = 4;
  if (closest.size() > kMaxSuggestions) closest.resize(kMaxSuggestions);
  return "; did you mean " + QuotedList(closest) + "?";
}

}  // namespace warpreel
