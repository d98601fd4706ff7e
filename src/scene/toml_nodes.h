#pragma once
// Small helpers for reading a toml++ tree with messages that point at the offending node.
#include <span>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "math/error.h"

namespace warpreel {

/// "file:line:col" of a node, or "--set KEY=VALUE" for values given on the command line.
std::string Where(const toml::source_region& region);

template <typename... Args>
[[noreturn]] void FailAt(const toml::source_region& region, fmt::format_string<Args...> f,
                         Args&&... args) {
  throw UserError(fmt::format("{}: {}", Where(region), fmt::format(f, std::forward<Args>(args)...)));
}

/// A TOML type name for messages ("a string", "an integer", ...).
std::string_view TypeName(const toml::node& node);

/// The number a node holds (integer or float), or a failure naming what was expected.
double NumberAt(const toml::node& node, std::string_view key);
long IntegerAt(const toml::node& node, std::string_view key);
const std::string& StringAt(const toml::node& node, std::string_view key);
/// A string drawn in the frame (a title, label or caption), at most max_bytes long.
const std::string& TextAt(const toml::node& node, std::string_view key, std::size_t max_bytes);
bool BoolAt(const toml::node& node, std::string_view key);
const toml::table& TableAt(const toml::node& node, std::string_view key);
const toml::array& ArrayAt(const toml::node& node, std::string_view key);

/// Fails at the key when it is not one of allowed, suggesting the nearest name.
void RejectUnknownKey(const toml::key& key, const toml::node& value, std::span<const std::string_view> allowed,
                      std::string_view table_name);

}  // namespace warpreel
