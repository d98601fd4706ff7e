#pragma once
// Typeset formulas kept between runs, one file per formula under the user's cache folder
// ($XDG_CACHE_HOME/warpreel/tex, or ~/.cache/warpreel/tex), keyed by a hash of all that decides
// the outline. An entry is written to a temporary name and renamed, so a crash never leaves half
// of one, and only formulas TeX set without error are written.
#include <optional>
#include <string>
#include <string_view>

#include "tex/path.h"

namespace warpreel::tex {

/// The first line of every entry, and part of every key: a change to how outlines are read or
/// converted changes it, so a cache written before is never read as the new conversion's.
inline constexpr std::string_view kEntryVersion = "warpreel-formula 2\n";

/// FNV-1a with 128 bits, as 32 hex digits: a name for a file, not a defence against collisions
/// made on purpose (a scene's author can only spoil its own pictures with one).
std::string HashHex(std::string_view bytes);

/// The folder of the cache: $XDG_CACHE_HOME/warpreel/tex, else $HOME/.cache/warpreel/tex, else "".
std::string DefaultCacheFolder();

class FormulaCache {
 public:
  /// folder "" keeps nothing between runs.
  explicit FormulaCache(std::string folder) : folder_(std::move(folder)) {}
  const std::string& folder() const { return folder_; }
  /// The entry of key, or nullopt when there is none or it does not read back whole.
  std::optional<Formula> load(const std::string& key) const;
  /// Writes the entry; a folder that cannot be written only costs the next run a TeX run.
  void store(const std::string& key, const Formula& formula) const;
  /// A small text file of the cache (the tools' versions), read and written the same way.
  std::optional<std::string> load_note(const std::string& name) const;
  void store_note(const std::string& name, const std::string& text) const;

 private:
  void write(const std::string& name, const std::string& bytes) const;
  std::string folder_;
};

/// The entry's bytes and back: every number in the shortest form that reads back exactly, so a
/// formula from the cache draws the same pixels as one just typeset.
std::string SerializeFormula(const Formula& formula);
std::optional<Formula> DeserializeFormula(std::string_view bytes);

}  // namespace warpreel::tex
