#include "scene/toml_nodes.h"

#include <cmath>

#include "math/names.h"

namespace warpreel {

std::string Where(const toml::source_region& region) {
  std::string path = region.path ? *region.path : std::string("<scene>");
  if (path.rfind("--set", 0) == 0 || region.begin.line == 0) return path;
  return fmt::format("{}:{}:{}", path, region.begin.line, region.begin.column);
}

std::string_view TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

double NumberAt(const toml::node& node, std::string_view key) {
  if (auto i = node.as_integer()) return static_cast<double>(i->get());
  if (auto f = node.as_floating_point()) {
    double v = f->get();
    if (!std::isfinite(v)) FailAt(node.source(), "{} must be a finite number, not {}", key, v);
    return v;
  }
  FailAt(node.source(), "{} must be a number, not {}", key, TypeName(node));
}

long IntegerAt(const toml::node& node, std::string_view key) {
  if (auto i = node.as_integer()) return static_cast<long>(i->get());
  if (auto f = node.as_floating_point(); f && std::isfinite(f->get()) && f->get() == std::floor(f->get()) &&
                                         std::abs(f->get()) < 9e15)
    return static_cast<long>(f->get());
  FailAt(node.source(), "{} must be an integer, not {}", key, TypeName(node));
}

const std::string& StringAt(const toml::node& node, std::string_view key) {
  if (auto s = node.as_string()) return s->get();
  FailAt(node.source(), "{} must be a string, not {}", key, TypeName(node));
}

const std::string& TextAt(const toml::node& node, std::string_view key, std::size_t max_bytes) {
  const std::string& text = StringAt(node, key);
  if (text.size() > max_bytes)
    FailAt(node.source(), "{} is {} bytes long; a {} may have at most {} ({} KiB)", key,
           text.size(), key, max_bytes, max_bytes / 1024);
  return text;
}

bool BoolAt(const toml::node& node, std::string_view key) {
  if (auto b = node.as_boolean()) return b->get();
  FailAt(node.source(), "{} must be true or false, not {}", key, TypeName(node));
}

const toml::table& TableAt(const toml::node& node, std::string_view key) {
  if (auto t = node.as_table()) return *t;
  FailAt(node.source(), "{} must be a table, not {}", key, TypeName(node));
}

const toml::array& ArrayAt(const toml::node& node, std::string_view key) {
  if (auto a = node.as_array()) return *a;
  FailAt(node.source(), "{} must be an array, not {}", key, TypeName(node));
}

void RejectUnknownKey(const toml::key& key, const toml::node& value, std::span<const std::string_view> allowed,
                      std::string_view table_name) {
  for (std::string_view a : allowed)
    if (key.str() == a) return;
  const toml::source_region& region = key.source().begin.line ? key.source() : value.source();
  FailAt(region, "unknown key \"{}\" in {}{}", key.str(), table_name, DidYouMean(key.str(), allowed));
}

}  // namespace warpreel
