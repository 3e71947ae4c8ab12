// JSON output for scene files (see json_text.hpp).
#include "io/json_text.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <system_error>

#include "volren/error.hpp"

namespace volren::json_text {

namespace {

constexpr std::size_t kWidth = 100;

template <class T>
std::string shortest(T v) {
  if (v == 0 && std::signbit(v)) return "-0.0";  // "-0" would read back as the integer 0
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  if (ec != std::errc()) {
    throw Error(ErrorCategory::internal, "number", "to_chars failed");
  }
  return std::string(buffer, end);
}

}  // namespace

Value& Value::add(std::string_view key, Value value) {
  items_.emplace_back(string(key, key), std::move(value));
  return items_.back().second;
}

Value& Value::push(Value value) {
  items_.emplace_back(std::string(), std::move(value));
  return items_.back().second;
}

std::string Value::inline_text() const {
  if (kind_ == Kind::scalar) return text_;
  std::string out = kind_ == Kind::object ? "{" : "[";
  for (std::size_t i = 0; i < items_.size(); ++i) {
    if (i > 0) out += ", ";
    if (kind_ == Kind::object) out += items_[i].first + ": ";
    out += items_[i].second.inline_text();
  }
  return out + (kind_ == Kind::object ? "}" : "]");
}

std::string Value::text() const {
  std::string out;
  write(0, 0, out);
  return out;
}

// `column` is where the value starts on its line.
void Value::write(std::size_t indent, std::size_t column, std::string& out) const {
  const std::string flat = inline_text();
  if (kind_ == Kind::scalar || column + flat.size() <= kWidth) {
    out += flat;
    return;
  }
  const std::string pad(indent + 2, ' ');
  out += kind_ == Kind::object ? "{\n" : "[\n";
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const std::string lead = pad + (kind_ == Kind::object ? items_[i].first + ": " : std::string());
    out += lead;
    items_[i].second.write(indent + 2, lead.size(), out);
    out += i + 1 < items_.size() ? ",\n" : "\n";
  }
  out += std::string(indent, ' ') + (kind_ == Kind::object ? "}" : "]");
}

std::string number(float v) { return shortest(v); }
std::string number(double v) { return shortest(v); }
std::string integer(std::int64_t v) { return std::to_string(v); }

std::string string(std::string_view s, std::string_view path) {
  try {
    return nlohmann::json(std::string(s)).dump();
  } catch (const nlohmann::json::exception&) {
    throw Error(ErrorCategory::invalid_argument, std::string(path),
                "is not valid UTF-8, which a JSON file cannot hold");
  }
}

}  // namespace volren::json_text
