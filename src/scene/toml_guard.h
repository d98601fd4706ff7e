#pragma once
// Screens scene text for what toml++ 3.3 (Debian bookworm's) cannot parse safely.
#include <string>
#include <string_view>

namespace warpreel {

/// Throws UserError at "source:line:col" for a non-ASCII character outside strings and comments, or
/// right after a line-ending backslash in a """ string. TOML rejects both anyway, but toml++ 3.3
/// reaches __builtin_unreachable while classifying such a character as whitespace (toml++ issues
/// #190 and #295): undefined behaviour on input a user can type, such as `label = θ`. And for a
/// string value of more than 64 KiB as written, which no text of a scene may be (kMaxTextBytes):
/// toml++ would take half a second to copy 20 MB before the loader refused it.
void RejectUnsafeToml(std::string_view text, const std::string& source);

}  // namespace warpreel
