// Finding a scene (file or built-in), reading it safely, and applying --set overrides.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include "math/names.h"
#include "scene/builtin.h"
#include "scene/load.h"
#include "scene/toml_guard.h"
#include "scene/toml_nodes.h"

namespace warpreel {

Scene SceneFromTable(const toml::table& root, const std::string& source, const std::string& name, bool allow_huge);

namespace {

constexpr std::size_t kMaxSceneBytes = 64 << 20;
constexpr int kPipeWaitMs = 10'000;

// The 0-based element a 1-based --set index names in array.
std::size_t ArrayIndex(const toml::array& array, const std::string& part, const std::string& walked,
                       const std::string& set) {
  char* end = nullptr;
  long index = std::strtol(part.c_str(), &end, 10);
  if (part.empty() || *end || index < 1 || static_cast<std::size_t>(index) > array.size())
    throw UserError(fmt::format("--set {}: there is no {} (the scene has {} of them, counted from 1)", set, walked,
                                array.size()));
  return static_cast<std::size_t>(index - 1);
}

// A node parsed from "v = <toml>", so that it carries "--set KEY=VALUE" as its source and
// messages about it name the flag rather than a line of the file.
toml::table ParseSetValue(const std::string& toml_value, const std::string& source) {
  toml::table parsed;
  try {
    RejectUnsafeToml("v = " + toml_value, source);
    parsed = toml::parse("v = " + toml_value, source);
  } catch (const toml::parse_error& e) {
    throw UserError(fmt::format("{}: {}", source, e.description()));
  }
  // "1\n[points]\ncount = 5" parses, but would silently drop everything after the 1
  if (parsed.size() != 1) throw UserError(fmt::format("{}: the value must be a single TOML value", source));
  return parsed;
}

// The node a --set path names: parts are table keys, or 1-based indices into arrays.
toml::node& ParentOf(toml::table& root, const std::vector<std::string>& parts, const std::string& set) {
  toml::node* at = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i];
    walked += (walked.empty() ? "" : ".") + part;
    if (toml::array* array = at->as_array()) {
      at = &array->at(ArrayIndex(*array, part, walked, set));
    } else if (toml::table* table = at->as_table()) {
      toml::node* next = table->get(part);
      if (!next) {
        // A missing table is created (--set view.scale=2 on a scene without [view])
        if (i + 2 == parts.size() || !std::isdigit(static_cast<unsigned char>(parts[i + 1][0]))) {
          table->insert(part, std::move(*ParseSetValue("{}", "--set " + set).get("v")));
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
  if (at->is_table() || at->is_array()) return *at;
  throw UserError(fmt::format("--set {}: {} is not a table", set, walked));
}

// The flag as messages show it: on one line, whatever its value holds.
std::string OneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += fmt::format("\\x{:02x}", static_cast<int>(c));
    else out += c;
  }
  return out;
}

// A --set as messages quote it: a long value (a label can be 4 KiB) is cut after 60 bytes, at a
// character's start, so that the message stays one readable line
std::string Quoted(const std::string& raw) {
  constexpr std::size_t kShown = 60;
  std::string line = OneLine(raw);
  if (line.size() <= kShown + 20) return line;
  std::size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(line[cut]) & 0xC0) == 0x80) --cut;
  return fmt::format("{}... ({} bytes)", line.substr(0, cut), raw.size());
}

void ApplySet(toml::table& root, const std::string& raw) {
  const std::string set = Quoted(raw);
  auto eq = raw.find('=');
  if (eq == std::string::npos || eq == 0)
    throw UserError(fmt::format("--set {}: expected KEY=VALUE, e.g. --set points.count=4096", set));
  std::string key = raw.substr(0, eq), value = raw.substr(eq + 1);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  if (parts.empty() || key.back() == '.' || OneLine(key) != key ||
      std::any_of(parts.begin(), parts.end(), [](auto& p) { return p.empty(); }))
    throw UserError(fmt::format("--set {}: {} is not a dotted path like stage.2.alpha_x", set, key));
  // The value is TOML (0.05, "cosine", [1, 2, 3]); anything else is taken as a string, quoted by
  // toml++ itself so that quotes and newlines in it stay part of the string
  std::string source = "--set " + set;
  toml::table parsed;
  try {
    parsed = ParseSetValue(value, source);
  } catch (const UserError&) {
    std::ostringstream quoted;
    quoted << toml::value<std::string>(value);
    parsed = ParseSetValue(quoted.str(), source);
  }
  toml::node& parent = ParentOf(root, parts, set);
  if (toml::array* array = parent.as_array()) {
    // stage.2={warp="square"} replaces a whole element
    std::size_t i = ArrayIndex(*array, parts.back(), key, set);
    array->replace(array->cbegin() + static_cast<std::ptrdiff_t>(i), std::move(*parsed.get("v")));
    return;
  }
  parent.as_table()->insert_or_assign(parts.back(), std::move(*parsed.get("v")));
}

std::string ReadSceneFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw UserError(fmt::format("{}: is a folder, not a scene file", path.string()));
  // A pipe, a FIFO or a device is read as it arrives, but never waited on for ever: a FIFO that no
  // one writes would otherwise hang the open itself
  bool regular = std::filesystem::is_regular_file(path, ec);
  struct File {
    int fd;
    ~File() { if (fd >= 0) ::close(fd); }
  } file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | (regular ? 0 : O_NONBLOCK))};
  int fd = file.fd;
  if (fd < 0) throw UserError(fmt::format("{}: cannot open the scene file: {}", path.string(), std::strerror(errno)));
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    if (!regular) {
      pollfd ready{fd, POLLIN, 0};
      if (::poll(&ready, 1, kPipeWaitMs) == 0)
        throw UserError(fmt::format("{}: nothing arrived for {} s; is anything writing to it?", path.string(),
                                    kPipeWaitMs / 1000));
    }
    ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n < 0) throw UserError(fmt::format("{}: cannot read the scene file: {}", path.string(), std::strerror(errno)));
    if (n == 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxSceneBytes)
      throw UserError(fmt::format("{}: larger than {} MB; a scene file is a few lines of TOML", path.string(),
                                  kMaxSceneBytes >> 20));
  }
}

}  // namespace

Scene ParseScene(std::string_view text, const std::string& source, const std::string& name,
                 const std::vector<std::string>& sets, bool allow_huge) {
  if (text.find('\0') != std::string_view::npos)
    throw UserError(fmt::format("{}: is a binary file, not a TOML scene", source));
  RejectUnsafeToml(text, source);
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    FailAt(e.source(), "{}", e.description());
  }
  for (const std::string& set : sets) ApplySet(root, set);
  return SceneFromTable(root, source, name, allow_huge);
}

std::vector<std::string> BuiltinSceneNames() {
  std::vector<std::string> names;
  for (const BuiltinScene& s : BuiltinScenes()) names.emplace_back(s.name);
  return names;
}

Scene LoadScene(std::string_view path_or_name, const std::vector<std::string>& sets, bool allow_huge) {
  std::filesystem::path path(path_or_name);
  std::error_code ec;
  bool looks_like_path = path.has_extension() || path_or_name.find('/') != std::string_view::npos;
  if (looks_like_path || std::filesystem::exists(path, ec)) {
    if (!std::filesystem::exists(path, ec)) throw UserError(fmt::format("{}: no such scene file", path.string()));
    return ParseScene(ReadSceneFile(path), path.string(), path.stem().string(), sets, allow_huge);
  }
  for (const BuiltinScene& s : BuiltinScenes())
    if (s.name == path_or_name) return ParseScene(s.text, std::string(s.name) + ".toml (built-in)", std::string(s.name), sets, allow_huge);
  std::vector<std::string_view> names;
  for (const BuiltinScene& s : BuiltinScenes()) names.push_back(s.name);
  throw UserError(fmt::format("no scene file or built-in scene named \"{}\"{}", path_or_name,
                              DidYouMean(path_or_name, names)));
}

}  // namespace warpreel
