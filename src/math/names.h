#pragma once
// Suggestions for misspelt names (warps, scenes, scene keys), so an error can say what was meant.
#include <span>
#include <string>
#include <string_view>

namespace warpreel {

/// Optimal string alignment distance (Levenshtein plus adjacent transpositions), case-insensitive.
int EditDistance(std::string_view a, std::string_view b);

/// `; did you mean "x"?` (or `"x" or "y"` on ties) for the candidates close to name; empty when
/// none is close. Close means within about a third of the name's length in edits, or containing
/// the name as a substring ("ggx" suggests ggx_ndf and ggx_vndf), or else having all of the name's
/// words in any order ("concentric_disk" suggests uniform_disk_concentric), the fewest others
/// first.
std::string DidYouMean(std::string_view name, std::span<const std::string_view> candidates);

}  // namespace warpreel
