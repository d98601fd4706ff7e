// Finding a scene (file or built-in), reading it safely, and applying --set overrides.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "math/names.h"
#include "scene/builtin.h"
#include "scene/load.h"
#include "scene/toml_nodes.h"

namespace warpreel {

Scene SceneFromTable(const toml::table& root, const std::string& source, const std::string& name);

namespace {

constexpr std::size_t kMaxSceneBytes = 64 << 20;

// The node a --set path names: parts are table keys, or 1-based indices into arrays.
toml::table& ParentOf(toml::table& root, const std::vector<std::string>& parts, const std::string& set) {
  toml::node* at = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    walked += (walked.empty() ? "" : ".") + part;
    if (toml::array* array = at->as_array()) {
      char* end = nullptr;
      long index = std::strtol(part.c_str(), &end, 10);
      if (part.empty() || *end || index < 1 || static_cast<std::size_t>(index) > array->size())
        throw UserError(fmt::format("--set {}: there is no {} (the scene has {} of them, counted from 1)", set,
                                    walked, array->size()));
      at = array->get(static_cast<std::size_t>(index - 1));
    } else if (toml::table* table = at->as_table()) {
      toml::node* next = table->get(part);
      if (!next) {
        // A missing table is created (--set view.scale=2 on a scene without [view])
        if (i + 2 == parts.size() || !std::isdigit(static_cast<unsigned char>(parts[i + 1][0]))) {
          table->insert(part, toml::table{});
          next = table->get(part);
        } else {
          throw UserError(fmt::format("--set {}: the scene has no {}", set, walked));
        }
      }
      at = next;
    } else {
      throw UserError(fmt::format("--set {}: {} is a value, not a table", set, walked.substr(0, walked.rfind('.'))));
    }
  }
  if (toml::table* table = at->as_table()) return *table;
  throw UserError(fmt::format("--set {}: {} is not a table", set, walked));
}

void ApplySet(toml::table& root, const std::string& set) {
  auto eq = set.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UserError(fmt::format("--set {}: expected KEY=VALUE, e.g. --set points.count=4096", set));
  std::string key = set.substr(0, eq), value = set.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.empty() || std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
    throw UserError(fmt::format("--set {}: {} is not a dotted path like stage.2.alpha_x", set, key));
  // The value is TOML (0.05, "cosine", [1, 2, 3]); a bare word is taken as a string
  std::string source = "--set " + set;
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    parsed = toml::parse(fmt::format("v = '{}'", value), source);
  }
  toml::table& parent = ParentOf(root, parts, set);
  if (parent.is_array_of_tables()) throw UserError(fmt::format("--set {}: cannot set a list of tables", set));
  parent.insert_or_assign(parts.back(), std::move(*parsed.get("v")));
}

std::string ReadSceneFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UserError(fmt::format("{}: is a folder, not a scene file", path.string()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(fmt::format("{}: cannot open the scene file", path.string()));
  std::string text;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxSceneBytes)
      throw UserError(fmt::format("{}: larger than {} MB; a scene file is a few lines of TOML", path.string(),
                                  kMaxSceneBytes >> 20));
  }
  return text;
}

}  // namespace

Scene ParseScene(std::string_view text, const std::string& source, const std::string& name,
                 const std::vector<std::string>& sets) {
  if (text.find('\0') != std::string_view::npos)
    throw UserError(fmt::format("{}: is a binary file, not a TOML scene", source));
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    FailAt(e.source(), "{}", e.description());
  }
  for (const std::string& set : sets) ApplySet(root, set);
  return SceneFromTable(root, source, name);
}

std::vector<std::string> BuiltinSceneNames() {
  std::vector<std::string> names;
  for (const BuiltinScene& s : BuiltinScenes()) names.emplace_back(s.name);
  return names;
}

Scene LoadScene(std::string_view path_or_name, const std::vector<std::string>& sets) {
  std::filesystem::path path(path_or_name);
  std::error_code ec;
  bool looks_like_path = path.has_extension() || path_or_name.find('/') != std::string_view::npos;
  if (looks_like_path || std::filesystem::exists(path, ec)) {
    if (!std::filesystem::exists(path, ec)) throw UserError(fmt::format("{}: no such scene file", path.string()));
    return ParseScene(ReadSceneFile(path), path.string(), path.stem().string(), sets);
  }
  for (const BuiltinScene& s : BuiltinScenes())
    if (s.name == path_or_name) return ParseScene(s.text, std::string(s.name) + ".toml (built-in)", std::string(s.name), sets);
  std::vector<std::string_view> names;
  for (const BuiltinScene& s : BuiltinScenes()) names.push_back(s.name);
  throw UserError(fmt::format("no scene file or built-in scene named \"{}\"{}", path_or_name,
                              DidYouMean(path_or_name, names)));
}

}  // namespace warpreel
