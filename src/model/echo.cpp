// Text a user gave, made safe to print in an error message (see echo.hpp).
#include "model/echo.hpp"

#include <cstdint>
#include <cstdio>

namespace volren::detail {

namespace {

/// Length of the well-formed UTF-8 sequence at text[i] (its code point in `cp`), or 0.
std::size_t utf8_length(std::string_view text, std::size_t i, std::uint32_t& cp) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char b = byte(i);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (b >= 0xC2 && b <= 0xDF) {
    n = 2;
    cp = b & 0x1Fu;
  } else if (b >= 0xE0 && b <= 0xEF) {
    n = 3;
    cp = b & 0x0Fu;
    if (b == 0xE0) lo = 0xA0;  // overlong
    if (b == 0xED) hi = 0x9F;  // surrogates
  } else if (b >= 0xF0 && b <= 0xF4) {
    n = 4;
    cp = b & 0x07u;
    if (b == 0xF0) lo = 0x90;  // overlong
    if (b == 0xF4) hi = 0x8F;  // beyond U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const unsigned char c = byte(i + k);
    if (c < (k == 1 ? lo : 0x80) || c > (k == 1 ? hi : 0xBF)) return 0;
    cp = (cp << 6) | (c & 0x3Fu);
  }
  return n;
}

std::string hex_escape(const char* form, unsigned value) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, form, value);
  return buffer;
}

/// Appends the escaped form of text[0, limit) (whole characters only) to `out`; returns whether
/// all of `text` was written.
bool append_escaped(std::string_view text, std::size_t limit, bool json_quotes, std::string& out) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b = static_cast<unsigned char>(text[i]);
    std::size_t n = 1;
    std::string piece;
    if (b < 0x80) {
      if (b < 0x20 || b == 0x7F) {
        piece = hex_escape("\\u%04x", b);
      } else if (json_quotes && (b == '"' || b == '\\')) {
        piece = {'\\', static_cast<char>(b)};
      } else {
        piece = static_cast<char>(b);
      }
    } else {
      std::uint32_t cp = 0;
      n = utf8_length(text, i, cp);
      if (n == 0) {
        n = 1;
        piece = hex_escape("\\x%02x", b);
      } else if (cp <= 0x9F) {
        piece = hex_escape("\\u%04x", cp);  // C1 controls: U+009B is a terminal's CSI
      } else {
        piece = text.substr(i, n);
      }
    }
    if (i + n > limit) return false;
    out += piece;
    i += n;
  }
  return true;
}

bool plain(std::string_view text) {
  for (const char c : text) {
    if (c < 0x20 || c > 0x7E) return false;
  }
  return true;
}

}  // namespace

std::string printable(std::string_view text, std::size_t limit) {
  if (text.size() <= limit && plain(text)) return std::string(text);
  std::string out;
  if (!append_escaped(text, text.size() <= limit ? text.size() : limit, false, out)) {
    out += "... (" + std::to_string(text.size()) + " bytes)";
  }
  return out;
}

std::string quoted(std::string_view text) {
  std::string out = "\"";
  if (append_escaped(text, text.size() <= kMaxEchoedBytes ? text.size() : kMaxEchoedBytes, true,
                     out)) {
    out += '"';
  } else {
    out += "...\" (" + std::to_string(text.size()) + " bytes)";
  }
  return out;
}

}  // namespace volren::detail
