#pragma once
// Scene files: TOML in, a validated Scene out, or a UserError naming file:line:col.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace warpreel {

/// Loads SCENE as the command line gives it: a path to a .toml file or a built-in scene's name.
/// Each of `sets` is KEY=VALUE, applied to the TOML before validation. allow_huge lifts the
/// limit on the point count (--allow-huge).
Scene LoadScene(std::string_view path_or_name, const std::vector<std::string>& sets = {}, bool allow_huge = false);

/// Parses scene text; source names it in messages, name becomes Scene::name.
Scene ParseScene(std::string_view text, const std::string& source, const std::string& name,
                 const std::vector<std::string>& sets = {}, bool allow_huge = false);

/// The names of the built-in scenes.
std::vector<std::string> BuiltinSceneNames();

/// The largest point count a scene may ask for without --allow-huge.
inline constexpr long kMaxPointCount = 4'000'000;
/// The largest with it: point ids are ints.
inline constexpr long kMaxHugePointCount = 1L << 30;
/// The longest title, label, panel title or chart caption, in bytes of UTF-8: a text is laid out
/// and drawn on every frame, and a frame holds a few lines of it (a formula has the same limit).
inline constexpr std::size_t kMaxTextBytes = 4096;

}  // namespace warpreel
