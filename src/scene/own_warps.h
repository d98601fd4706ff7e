#pragma once
// A scene's own warps ([[warp]] tables: formulas, see formula/formula_warp.h) and the lookup
// that finds a stage's warp among them first, then among the built-ins.
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "warps/warp.h"

namespace warpreel {

/// The warps of the [[warp]] list, compiled; throws UserError at file:line:col.
std::vector<std::shared_ptr<const Warp>> OwnWarpsAt(const toml::node& list);

struct WarpLookup {
  std::span<const std::shared_ptr<const Warp>> own;
  /// The scene's own warp of that name, else the built-in one, else nullptr.
  const Warp* find(std::string_view name) const;
  /// Every name a stage may give, for "did you mean".
  std::vector<std::string_view> names() const;
};

}  // namespace warpreel
