// How error messages show text a user gave (a scene file's strings and keys, a type name):
// control characters escaped, so a file cannot drive the terminal that prints its errors, and
// long text cut, so a 100 MB string does not become a 100 MB message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace volren::detail {

/// How much of a value an error message shows, in bytes of the value.
inline constexpr std::size_t kMaxEchoedBytes = 80;

/// `text` with control characters (U+0000-U+001F, U+007F, U+0080-U+009F) written as \u00XX and
/// bytes that are not UTF-8 as \xNN; when `text` is longer than `limit` bytes, its first
/// characters up to `limit` bytes followed by "... (N bytes)".
std::string printable(std::string_view text, std::size_t limit = kMaxEchoedBytes);

/// `text` as a JSON string literal, as printable() writes it (quotes and backslashes escaped
/// too); a long one as "first 80 bytes..." (N bytes).
std::string quoted(std::string_view text);

/// Items joined by ", ", each printable(); at most `max_items` of them, then "... (N in all)".
/// `Range` is any range of std::string or std::string_view.
template <class Range>
std::string printable_list(const Range& items, std::size_t max_items = 20) {
  std::string out;
  std::size_t n = 0;
  for (const auto& item : items) {
    if (n < max_items) {
      if (n > 0) out += ", ";
      out += printable(item);
    }
    ++n;
  }
  if (n > max_items) out += ", ... (" + std::to_string(n) + " in all)";
  return out;
}

}  // namespace volren::detail
