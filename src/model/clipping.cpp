// Clip planes and boxes (volren/clipping.hpp): units, construction and validation.
#include "volren/clipping.hpp"

#include <cmath>
#include <string>

#include "model/echo.hpp"
#include "volren/animation.hpp"
#include "volren/error.hpp"

namespace volren {

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void require_normal(Vec3 n, const std::string& argument) {
  if (!finite(n)) fail(argument, "must be finite");
  if (!(n.x != 0.0f || n.y != 0.0f || n.z != 0.0f)) fail(argument, "must not be zero");
  // Its length in double: a normal of components near FLT_MAX is a direction too.
  const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
  if (!(len >= 1e-30)) fail(argument, "is too short to give a direction (length below 1e-30)");
}

}  // namespace

const char* to_string(ClipUnits units) noexcept {
  return units == ClipUnits::physical ? "physical" : "box";
}

ClipUnits parse_clip_units(const std::string& name, const std::string& argument) {
  if (name == "box") return ClipUnits::box;
  if (name == "physical") return ClipUnits::physical;
  fail(argument, "must be \"box\" or \"physical\", got " + detail::quoted(name));
}

ClipPlane ClipPlane::through(Vec3 point, Vec3 normal, ClipUnits units) {
  require_normal(normal, "normal");
  if (!finite(point)) fail("point", "must be finite");
  const double len = std::sqrt(double(normal.x) * normal.x + double(normal.y) * normal.y +
                               double(normal.z) * normal.z);
  const double d =
      (double(normal.x) * point.x + double(normal.y) * point.y + double(normal.z) * point.z) / len;
  if (!std::isfinite(static_cast<float>(d))) fail("point", "gives an offset outside float's range");
  return {normal, static_cast<float>(d), units};
}

bool operator==(const ClipBox& a, const ClipBox& b) {
  if (!(a.center == b.center && a.size == b.size && a.units == b.units)) return false;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (a.rotation.m[r][c] != b.rotation.m[r][c]) return false;
    }
  }
  return true;
}

void validate_clipping(const Clipping& clipping, const std::string& argument) {
  for (std::size_t i = 0; i < clipping.planes.size(); ++i) {
    const ClipPlane& p = clipping.planes[i];
    const std::string at = argument + ".planes[" + std::to_string(i) + "]";
    require_normal(p.normal, at + ".normal");
    if (!std::isfinite(p.offset)) fail(at + ".offset", "must be finite");
    if (p.units != ClipUnits::box && p.units != ClipUnits::physical) {
      fail(at + ".units", "must be box or physical");
    }
  }
  for (std::size_t i = 0; i < clipping.boxes.size(); ++i) {
    const ClipBox& b = clipping.boxes[i];
    const std::string at = argument + ".boxes[" + std::to_string(i) + "]";
    if (!finite(b.center)) fail(at + ".center", "must be finite");
    if (!finite(b.size)) fail(at + ".size", "must be finite");
    if (!(b.size.x > 0.0f && b.size.y > 0.0f && b.size.z > 0.0f)) {
      fail(at + ".size", "each edge length must be > 0");
    }
    const std::string rotation = at + ".rotation";
    quat_from_matrix(b.rotation, rotation.c_str());
    if (b.units != ClipUnits::box && b.units != ClipUnits::physical) {
      fail(at + ".units", "must be box or physical");
    }
  }
}

}  // namespace volren
