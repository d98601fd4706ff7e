#include "scene/toml_guard.h"

#include <vector>

#include <fmt/format.h>

#include "math/error.h"
#include "scene/load.h"

namespace warpreel {
namespace {

constexpr std::size_t kMaxWrittenString = 64 * 1024;

bool Ascii(char c) {
  return static_cast<unsigned char>(c) < 0x80;
}
bool Space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}
// Where toml++ ends a bare value (a number, a date, true): every character before it is classified
bool EndsBareValue(char c) {
  return Space(c) || c == '\n' || c == ',' || c == ']' || c == '}' || c == '#';
}

/// Follows the text as toml++'s parser does, just far enough to know where strings are: a quote
/// opens one only where a key or a value begins. Elsewhere toml++ reads on, classifying every
/// character, so a non-ASCII one there is refused. On text that is not TOML this may stop early
/// or late; toml++ then fails at its own first error, which comes no later than ours.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  void Run() {
    if (text_.substr(0, 3) == "\xef\xbb\xbf") i_ = 3;  // a UTF-8 byte order mark is allowed
    while (i_ < text_.size()) {
      char c = text_[i_];
      if (Space(c)) {
        Advance();
      } else if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') Advance();
      } else if (c == '\n') {
        Advance();
        if (nesting_.empty()) expect_ = Expect::Key, header_ = false;
      } else if (!Ascii(c)) {
        Fail(
            "outside a quoted string; TOML allows non-ASCII characters only in strings and "
            "comments");
      } else if (expect_ == Expect::Key) {
        Key(c);
      } else if (expect_ == Expect::Value) {
        Value(c);
      } else {
        After(c);
      }
    }
  }

 private:
  enum class Expect { Key, Value, After };

  void Key(char c) {
    if (c == '"' || c == '\'') {
      String(c);
    } else if (c == '[' && nesting_.empty() && !header_) {
      header_ = true;  // [table] or [[array of tables]]: keys up to ']'
      Advance();
    } else if (c == ']' && header_) {
      Advance();
      expect_ = Expect::After;
    } else if (c == '=') {
      Advance();
      expect_ = Expect::Value;
    } else if (c == '}' && Inside('{')) {
      Close();
    } else {
      Advance();
    }
  }

  void Value(char c) {
    if (c == '"' || c == '\'') {
      std::size_t start = i_;
      int line = line_, column = column_;
      String(c);
      // A huge one is refused before toml++ parses and copies it (20 MB took 0.5 s): the loader
      // refuses every text over 4 KiB anyway, and 4 KiB take at most 24 KiB to write (\u0041)
      std::size_t quotes = text_.substr(start, 3) == std::string(3, c) ? 6 : 2;
      std::size_t written = i_ - start > quotes ? i_ - start - quotes : 0;
      if (written > kMaxWrittenString)
        throw UserError(
            fmt::format("{}: a string of {} bytes; a title, label or caption may have at "
                        "most {} ({} KiB)",
                        Location(line, column), written, kMaxTextBytes, kMaxTextBytes / 1024));
      expect_ = Expect::After;
    } else if (c == '[' || c == '{') {
      nesting_.push_back(c);
      Advance();
      expect_ = c == '[' ? Expect::Value : Expect::Key;
    } else if ((c == ']' && Inside('[')) || (c == '}' && Inside('{'))) {
      Close();
    } else {
      // A bare value, classified up to its end
      while (i_ < text_.size() && !EndsBareValue(text_[i_])) {
        if (!Ascii(text_[i_]))
          Fail("in a value; TOML allows non-ASCII characters only in strings and comments");
        Advance();
      }
      expect_ = Expect::After;
    }
  }

  void After(char c) {
    if (c == ',' && !nesting_.empty()) {
      expect_ = nesting_.back() == '[' ? Expect::Value : Expect::Key;
      Advance();
    } else if ((c == ']' && Inside('[')) || (c == '}' && Inside('{'))) {
      Close();
    } else {
      Advance();  // not TOML; toml++ stops here with its own message
    }
  }

  bool Inside(char bracket) const { return !nesting_.empty() && nesting_.back() == bracket; }

  void Close() {
    nesting_.pop_back();
    Advance();
    expect_ = Expect::After;
  }

  bool At(std::string_view s) const { return text_.substr(i_, s.size()) == s; }

  void Advance() {
    if (text_[i_] == '\n')
      ++line_, column_ = 1;
    else if ((static_cast<unsigned char>(text_[i_]) & 0xC0) != 0x80)
      ++column_;  // UTF-8 continuation bytes share a column
    ++i_;
  }

  void String(char quote) {
    std::string triple(3, quote);
    bool multiline = At(triple), basic = quote == '"';
    for (int k = 0; k < (multiline ? 3 : 1); ++k) Advance();
    while (i_ < text_.size()) {
      char c = text_[i_];
      if (multiline && At(triple)) {
        // Up to two more quotes belong to the string: """a""""" ends after a""
        for (int k = 0; k < 5 && i_ < text_.size() && text_[i_] == quote; ++k) Advance();
        return;
      }
      if (!multiline && (c == quote || c == '\n')) {
        if (c == quote) Advance();
        return;
      }
      if (basic && c == '\\') {
        Advance();
        if (multiline)
          LineEndingBackslash();
        else if (i_ < text_.size() && text_[i_] != '\n')
          Advance();
        continue;
      }
      Advance();
    }
  }

  // After a backslash in a """ string toml++ classifies each following character as whitespace
  // or not (to trim a line-ending backslash), the first non-ASCII one included
  void LineEndingBackslash() {
    std::size_t start = i_;
    while (i_ < text_.size() && (Space(text_[i_]) || text_[i_] == '\n')) Advance();
    if (i_ < text_.size() && !Ascii(text_[i_]))
      Fail("after a backslash in a \"\"\" string; put an ASCII character first");
    if (i_ == start && i_ < text_.size()) Advance();  // an ordinary escape such as \n or \"
  }

  [[noreturn]] void Fail(std::string_view why) const {
    throw UserError(fmt::format("{}: {} {}", Location(line_, column_), CodePoint(), why));
  }

  // "file:line:col", or the flag alone for a --set value (its "v = " line is not the user's)
  std::string Location(int line, int column) const {
    if (source_.rfind("--set", 0) == 0) return source_;
    return fmt::format("{}:{}:{}", source_, line, column);
  }

  /// "U+03B8" for the UTF-8 sequence at i_, or "byte 0xff" when it is not UTF-8.
  std::string CodePoint() const {
    auto byte = [&](std::size_t k) {
      return static_cast<unsigned char>(k < text_.size() ? text_[k] : 0);
    };
    unsigned lead = byte(i_);
    int length = lead >= 0xF0 && lead < 0xF8 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC2 ? 2 : 0;
    unsigned code = length ? lead & (0x7F >> length) : 0;
    for (int k = 1; k < length; ++k) {
      if ((byte(i_ + k) & 0xC0) != 0x80) length = 0;
      code = code << 6 | (byte(i_ + k) & 0x3F);
    }
    if (!length) return fmt::format("byte 0x{:02x}", lead);
    return fmt::format("U+{:04X}", code);
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t i_ = 0;
  int line_ = 1, column_ = 1;
  Expect expect_ = Expect::Key;
  bool header_ = false;
  std::vector<char> nesting_;  ///< the open '[' of arrays and '{' of inline tables
};

}  // namespace

void RejectUnsafeToml(std::string_view text, const std::string& source) {
  Scanner(text, source).Run();
}

}  // namespace warpreel
