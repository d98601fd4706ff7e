#pragma once
// The scenes of animations/, compiled into the binary.
#include <span>
#include <string_view>

namespace warpreel {

/// One built-in scene: its name (the file stem) and its TOML text.
struct BuiltinScene {
  std::string_view name;
  std::string_view text;
};

/// Every scene of animations/, sorted by file name.
std::span<const BuiltinScene> BuiltinScenes();

}  // namespace warpreel
