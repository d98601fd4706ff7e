#pragma once
// Just enough JSON for the API of `warpreel serve`: strings escaped, numbers that round-trip,
// and null where a number is not finite (JSON has no NaN).
#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace warpreel::serve {

/// s as a JSON string literal.
inline std::string JsonString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\')
      out += {'\\', c};
    else if (c == '\n')
      out += "\\n";
    else if (u < 0x20)
      out += fmt::format("\\u{:04x}", u);
    else
      out += c;
  }
  return out + "\"";
}

/// x with enough digits to round-trip, or null.
inline std::string JsonNumber(double x) {
  return std::isfinite(x) ? fmt::format("{}", x) : std::string("null");
}

inline std::string JsonBool(bool b) {
  return b ? "true" : "false";
}

}  // namespace warpreel::serve
