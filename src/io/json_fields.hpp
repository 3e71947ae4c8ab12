// Strict readers for the fields of a JSON scene file, shared by src/io/scene.cpp and
// src/io/scene_animation.cpp: wrong types, missing keys, unknown keys and out-of-range values
// fail with Error(invalid_argument) whose argument is the key path ("passes[1].factors.emission").
// Keys in key paths and values in messages are shown through detail::printable and
// detail::quoted (src/model/echo.hpp): control characters escaped, long text cut.
//
// Paths are std::string_view. The readers that return a reference into the document
// (object_at, array_at, require, volume_ref) therefore take no reference to a temporary, so a
// result bound to a reference cannot dangle even when the path is built in the call
// (`const json& p = array_at(require(key, at, "passes"), member(at, "passes"))`), and g++ 13's
// -Wdangling-reference has nothing to flag.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "model/echo.hpp"
#include "volren/math.hpp"
#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren {
class Error;
}

namespace volren::json_fields {

using json = nlohmann::json;

[[noreturn]] void fail(std::string_view path, const std::string& rule);
/// The rule of an Error: its what() without the leading "argument: ".
std::string rule_of(const Error& e);

/// "path.key" ("key" at the root, where `path` is empty); `key` as detail::printable shows it.
std::string member(std::string_view path, std::string_view key);
/// "path[i]".
std::string element(std::string_view path, std::size_t i);
/// "got <type name>", for "expected ..., got ..." messages.
std::string got(const json& j);
/// `j` for a message: compact JSON of at most detail::kMaxEchoedBytes bytes ("..." where cut;
/// a string as detail::quoted writes it).
std::string echo(const json& j);
/// The names (keys of a map) for a message, as detail::printable_list lists them; "none" when
/// there are none.
template <class Map>
std::string key_list(const Map& map);

/// Every key of `obj` must be one of `allowed`; `context` ("for a raw volume") is added to the
/// message.
void check_keys(const json& obj, std::string_view path,
                std::initializer_list<std::string_view> allowed, const char* context = nullptr);
/// The value at `key`, or nullptr when the key is absent.
const json* find(const json& obj, std::string_view key);
/// The value at `key`; fails naming path.key when it is absent.
const json& require(const json& obj, std::string_view path, std::string_view key);

/// `j` itself, after checking that it is an object.
const json& object_at(const json& j, std::string_view path);
/// `j` itself, after checking that it is an array (of `size` elements unless `size` is 0).
const json& array_at(const json& j, std::string_view path, std::size_t size = 0);

double number(const json& j, std::string_view path);  ///< finite number
/// A finite number that rounds to a finite float (so FLT_MAX's shortest decimal, 3.4028235e38,
/// which is slightly above FLT_MAX, reads as FLT_MAX).
float finite_float(const json& j, std::string_view path);
float positive_float(const json& j, std::string_view path);  ///< finite_float, > 0
/// An integer in [lo, hi].
std::int64_t integer(const json& j, std::string_view path, std::int64_t lo, std::int64_t hi);
bool boolean(const json& j, std::string_view path);
std::string string_at(const json& j, std::string_view path);
/// A file name: a string, not empty, at most kMaxFileNameBytes long.
std::string file_name(const json& j, std::string_view path);
/// Longer names cannot be opened (PATH_MAX on Linux), and would only fill error messages.
inline constexpr std::size_t kMaxFileNameBytes = 4096;
/// [x, y, z] of finite floats.
Vec3 vec3(const json& j, std::string_view path);
/// [[r0], [r1], [r2]]: a 3x3 matrix given as its rows of 3 finite floats (m[row][col]).
Mat3 mat3(const json& j, std::string_view path);
/// [[a, b, c], ...] in degrees: Camera::rotate(a, b, c) for each, in order, from the identity.
Mat3 rotate_list(const json& j, std::string_view path);
/// A float in (0, 1] (Pass::opacity_threshold).
float opacity_threshold(const json& j, std::string_view path);
/// {"emission": f, "absorption": f, "reflection": f}, each optional, onto `factors`.
void parse_factors(const json& j, std::string_view path, Factors& factors);
/// The volume a name (string) refers to; fails listing the declared names when it is unknown.
const Volume& volume_ref(const json& j, std::string_view path,
                         const std::map<std::string, Volume>& volumes);

template <class Map>
std::string key_list(const Map& map) {
  // A plain copy of the keys: clang's std::views::keys rejects libstdc++ 12's map.
  std::vector<std::string_view> keys;
  keys.reserve(map.size());
  for (const auto& entry : map) keys.emplace_back(entry.first);
  return keys.empty() ? std::string("none") : detail::printable_list(keys);
}

}  // namespace volren::json_fields
