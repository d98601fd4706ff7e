#pragma once
// Text that every backend accepts: valid UTF-8 without control characters (an XML parser rejects
// them, Cairo stops drawing at invalid UTF-8), and its XML-escaped form.
#include <string>
#include <string_view>

namespace warpreel {

/// s with each invalid UTF-8 byte and each XML-forbidden noncharacter replaced by U+FFFD and
/// each control character (C0, DEL, C1) by a space. The raster draws this string too, so a
/// frame and its SVG show the same characters.
std::string ValidUtf8(std::string_view s);

/// Appends s to out with &, <, >, " and ' escaped, safe in character data and attributes.
void AppendXmlEscaped(std::string& out, std::string_view s);

}  // namespace warpreel
