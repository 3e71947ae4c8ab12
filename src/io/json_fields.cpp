// Strict JSON field readers for scene files (see json_fields.hpp).
#include "io/json_fields.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "volren/camera.hpp"
#include "volren/error.hpp"

namespace volren::json_fields {

void fail(std::string_view path, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, std::string(path), rule);
}

std::string rule_of(const Error& e) {
  const std::string what = e.what();
  const std::string prefix = e.argument() + ": ";
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

std::string member(std::string_view path, std::string_view key) {
  std::string out(path);
  if (!out.empty()) out += '.';
  out += detail::printable(key);
  return out;
}

std::string element(std::string_view path, std::size_t i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

std::string got(const json& j) { return std::string("got ") + j.type_name(); }

namespace {

// Stops once `out` is longer than `limit`, so a huge or deep value costs no more than the
// part shown (and the recursion is at most `limit` deep: every level writes a bracket).
void append_compact(const json& j, std::string& out, std::size_t limit) {
  if (out.size() > limit) return;
  if (j.is_string()) {
    out += detail::quoted(j.get_ref<const std::string&>());
  } else if (j.is_array()) {
    out += '[';
    bool first = true;
    for (const json& e : j) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      append_compact(e, out, limit);
    }
    out += ']';
  } else if (j.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& item : j.items()) {
      if (out.size() > limit) return;
      if (!first) out += ',';
      first = false;
      out += detail::quoted(item.key()) + ':';
      append_compact(item.value(), out, limit);
    }
    out += '}';
  } else {
    out += j.dump();  // a number, true, false or null: short
  }
}

}  // namespace

std::string echo(const json& j) {
  if (j.is_string()) return detail::quoted(j.get_ref<const std::string&>());
  std::string out;
  append_compact(j, out, detail::kMaxEchoedBytes);
  if (out.size() > detail::kMaxEchoedBytes) {
    std::size_t cut = detail::kMaxEchoedBytes;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
    out.resize(cut);
    out += "...";
  }
  return out;
}

void check_keys(const json& obj, std::string_view path,
                std::initializer_list<std::string_view> allowed, const char* context) {
  for (const auto& item : obj.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || item.key() == a;
    if (!known) {
      std::string rule = "unknown key";
      if (context != nullptr) rule += std::string(" ") + context;
      rule += "; expected one of: ";
      bool first = true;
      for (std::string_view a : allowed) {
        if (!first) rule += ", ";
        rule += a;
        first = false;
      }
      fail(member(path, item.key()), rule);
    }
  }
}

const json* find(const json& obj, std::string_view key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& require(const json& obj, std::string_view path, std::string_view key) {
  const json* j = find(obj, key);
  if (j == nullptr) fail(member(path, key), "required key is missing");
  return *j;
}

const json& object_at(const json& j, std::string_view path) {
  if (!j.is_object()) fail(path, "expected an object, " + got(j));
  return j;
}

const json& array_at(const json& j, std::string_view path, std::size_t size) {
  if (!j.is_array()) fail(path, "expected an array, " + got(j));
  if (size != 0 && j.size() != size) {
    fail(path, "expected " + std::to_string(size) + " elements, got " + std::to_string(j.size()));
  }
  return j;
}

double number(const json& j, std::string_view path) {
  if (!j.is_number()) fail(path, "expected a number, " + got(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be finite");
  return v;
}

float finite_float(const json& j, std::string_view path) {
  const double v = number(j, path);
  // Halfway between FLT_MAX and 2^128: from there on a double rounds to infinity as a float.
  constexpr double kFloatOverflow = 0x1.ffffffp+127;
  if (!(std::abs(v) < kFloatOverflow)) fail(path, "is outside the float range");
  return static_cast<float>(v);
}

float positive_float(const json& j, std::string_view path) {
  const float v = finite_float(j, path);
  if (!(v > 0.0f)) fail(path, "must be > 0, got " + echo(j));
  return v;
}

std::int64_t integer(const json& j, std::string_view path, std::int64_t lo, std::int64_t hi) {
  if (!j.is_number_integer()) fail(path, "expected an integer, " + got(j));
  bool in_range = false;
  std::int64_t v = 0;
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    in_range = u <= static_cast<std::uint64_t>(hi);
    v = in_range ? static_cast<std::int64_t>(u) : hi;
  } else {
    v = j.get<std::int64_t>();
    in_range = v >= lo && v <= hi;
  }
  if (!in_range || v < lo) {
    fail(path,
         "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + echo(j));
  }
  return v;
}

bool boolean(const json& j, std::string_view path) {
  if (!j.is_boolean()) fail(path, "expected true or false, " + got(j));
  return j.get<bool>();
}

std::string string_at(const json& j, std::string_view path) {
  if (!j.is_string()) fail(path, "expected a string, " + got(j));
  return j.get<std::string>();
}

std::string file_name(const json& j, std::string_view path) {
  std::string name = string_at(j, path);
  if (name.empty()) fail(path, "file name is empty");
  if (name.size() > kMaxFileNameBytes) {
    fail(path, "file name " + detail::quoted(name) + " is longer than " +
                   std::to_string(kMaxFileNameBytes) + " bytes");
  }
  return name;
}

Vec3 vec3(const json& j, std::string_view path) {
  array_at(j, path, 3);
  return {finite_float(j[0], element(path, 0)), finite_float(j[1], element(path, 1)),
          finite_float(j[2], element(path, 2))};
}

Mat3 mat3(const json& j, std::string_view path) {
  array_at(j, path, 3);
  Mat3 m;
  for (std::size_t r = 0; r < 3; ++r) {
    const std::string row = element(path, r);
    array_at(j[r], row, 3);
    for (std::size_t c = 0; c < 3; ++c) m.m[r][c] = finite_float(j[r][c], element(row, c));
  }
  return m;
}

Mat3 rotate_list(const json& j, std::string_view path) {
  array_at(j, path);
  Camera c;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = element(path, i);
    const json& r = j[i];
    if (!r.is_array() || r.size() != 3) fail(at, "expected [a, b, c] in degrees, got " + echo(r));
    c.rotate(number(r[0], element(at, 0)), number(r[1], element(at, 1)),
             number(r[2], element(at, 2)));
  }
  return c.rotation;
}

float opacity_threshold(const json& j, std::string_view path) {
  const float tau = finite_float(j, path);
  if (!(tau > 0.0f && tau <= 1.0f)) fail(path, "must be in (0, 1], got " + echo(j));
  return tau;
}

void parse_factors(const json& j, std::string_view path, Factors& factors) {
  object_at(j, path);
  check_keys(j, path, {"emission", "absorption", "reflection"});
  if (const json* f = find(j, "emission")) {
    factors.emission = finite_float(*f, member(path, "emission"));
  }
  if (const json* f = find(j, "absorption")) {
    factors.absorption = finite_float(*f, member(path, "absorption"));
  }
  if (const json* f = find(j, "reflection")) {
    factors.reflection = finite_float(*f, member(path, "reflection"));
  }
}

const Volume& volume_ref(const json& j, std::string_view path,
                         const std::map<std::string, Volume>& volumes) {
  const std::string name = string_at(j, path);
  const auto it = volumes.find(name);
  if (it == volumes.end()) {
    fail(path, "unknown volume " + detail::quoted(name) + " (declared: " + key_list(volumes) + ")");
  }
  return it->second;
}

}  // namespace volren::json_fields
