// JSON output for scene files: a value tree whose scalars are already written out, and the
// layout the repository's scene files use (one line where it fits in 100 columns).
//
// Scalars are kept as text because nlohmann::json would print a float's double value
// (0.1f as 0.10000000149011612); number(float) writes the shortest decimal that reads back
// as the same float.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace volren::json_text {

class Value {
 public:
  static Value object() { return Value(Kind::object); }
  static Value array() { return Value(Kind::array); }
  /// A scalar already written as JSON text (number(), string(), "true", ...).
  static Value scalar(std::string text) {
    Value v(Kind::scalar);
    v.text_ = std::move(text);
    return v;
  }

  /// Appends a member to an object (the key is quoted and escaped here).
  Value& add(std::string_view key, Value value);
  /// Appends an element to an array.
  Value& push(Value value);

  bool is_scalar() const { return kind_ == Kind::scalar; }
  bool is_object() const { return kind_ == Kind::object; }
  bool empty() const { return items_.empty(); }

  /// One line with ", " and ": " separators, as the examples in SPEC §14 are written.
  std::string inline_text() const;
  /// inline_text() where it fits in 100 columns, else one member or element per line, indented
  /// by 2, recursively; ends without a newline.
  std::string text() const;

 private:
  enum class Kind { scalar, object, array };
  explicit Value(Kind kind) : kind_(kind) {}
  void write(std::size_t indent, std::size_t column, std::string& out) const;

  Kind kind_;
  std::string text_;
  std::vector<std::pair<std::string, Value>> items_;  ///< quoted keys; empty in arrays
};

/// The shortest decimal that reads back (as a double, then rounded to float, as the scene
/// parser reads numbers) as `v`; "-0.0" for negative zero. `v` must be finite.
std::string number(float v);
/// The shortest decimal that reads back as `v`; `v` must be finite.
std::string number(double v);
std::string integer(std::int64_t v);
/// A JSON string literal (quoted and escaped). Throws Error(invalid_argument) naming `path`
/// when `s` is not valid UTF-8.
std::string string(std::string_view s, std::string_view path);

}  // namespace volren::json_text
