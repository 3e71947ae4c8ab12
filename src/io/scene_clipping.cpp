// Scene-file clip planes and boxes (see scene_clipping.hpp).
#include "io/scene_clipping.hpp"

#include <nlohmann/json.hpp>
#include <string>

#include "io/json_fields.hpp"
#include "volren/error.hpp"

namespace volren::scene_detail {

namespace {

using json_fields::array_at;
using json_fields::check_keys;
using json_fields::element;
using json_fields::fail;
using json_fields::find;
using json_fields::finite_float;
using json_fields::member;
using json_fields::object_at;
using json_fields::positive_float;
using json_fields::require;
using json_fields::rule_of;
using json_fields::string_at;
using json_fields::vec3;
using nlohmann::json;

Vec3 normal_at(const json& j, const std::string& path) {
  const Vec3 n = vec3(j, path);
  if (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f) fail(path, "a clip plane normal must not be zero");
  return n;
}

Vec3 size_at(const json& j, const std::string& path) {
  array_at(j, path, 3);
  return {positive_float(j[0], element(path, 0)), positive_float(j[1], element(path, 1)),
          positive_float(j[2], element(path, 2))};
}

ClipPlane parse_plane(const json& j, const std::string& path, ClipUnits units) {
  object_at(j, path);
  check_keys(j, path, {"normal", "offset", "point"});
  const Vec3 n = normal_at(require(j, path, "normal"), member(path, "normal"));
  const json* offset = find(j, "offset");
  const json* point = find(j, "point");
  if ((offset != nullptr) == (point != nullptr)) {
    fail(path, "give \"offset\" or \"point\" (exactly one)");
  }
  if (offset) return {n, finite_float(*offset, member(path, "offset")), units};
  const std::string at = member(path, "point");
  const Vec3 p = vec3(*point, at);
  try {
    return ClipPlane::through(p, n, units);
  } catch (const Error& e) {
    fail(at, rule_of(e));
  }
}

ClipBox parse_box(const json& j, const std::string& path, ClipUnits units) {
  object_at(j, path);
  check_keys(j, path, {"center", "size", "rotate", "rotation"});
  ClipBox box;
  box.units = units;
  if (const json* v = find(j, "center")) box.center = vec3(*v, member(path, "center"));
  box.size = size_at(require(j, path, "size"), member(path, "size"));
  const json* rotate = find(j, "rotate");
  const json* rotation = find(j, "rotation");
  if (rotate && rotation)
    fail(member(path, "rotation"), "give \"rotate\" or \"rotation\", not both");
  if (rotate) box.rotation = json_fields::rotate_list(*rotate, member(path, "rotate"));
  if (rotation) {
    const std::string at = member(path, "rotation");
    box.rotation = json_fields::mat3(*rotation, at);
    try {
      (void)quat_from_matrix(box.rotation, at.c_str());
    } catch (const Error& e) {
      fail(at, rule_of(e));
    }
  }
  return box;
}

}  // namespace

void parse_clip_list(const json& j, const std::string& path, Clipping& out) {
  array_at(j, path);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = element(path, i);
    const json& c = object_at(j[i], at);
    check_keys(c, at, {"plane", "box", "units"});
    ClipUnits units = ClipUnits::box;
    if (const json* u = find(c, "units")) {
      const std::string uat = member(at, "units");
      units = parse_clip_units(string_at(*u, uat), uat);
    }
    const json* plane = find(c, "plane");
    const json* box = find(c, "box");
    if ((plane != nullptr) == (box != nullptr)) {
      fail(at, "a clip object is {\"plane\": {...}} or {\"box\": {...}} (exactly one)");
    }
    if (plane) out.planes.push_back(parse_plane(*plane, member(at, "plane"), units));
    if (box) out.boxes.push_back(parse_box(*box, member(at, "box"), units));
  }
}

void parse_clip_keys(const json& j, const std::string& path, int frame, const Pass& pass,
                     PassAnimation& out) {
  if (const json* planes = find(j, "clip_planes")) {
    const std::string at = member(path, "clip_planes");
    array_at(*planes, at);
    if (planes->size() > pass.clipping.planes.size()) {
      fail(at, "has " + std::to_string(planes->size()) + " entries but the pass has " +
                   std::to_string(pass.clipping.planes.size()) + " clip planes");
    }
    if (out.clip_planes.size() < planes->size()) out.clip_planes.resize(planes->size());
    for (std::size_t i = 0; i < planes->size(); ++i) {
      const std::string pat = element(at, i);
      const json& k = object_at((*planes)[i], pat);
      check_keys(k, pat, {"normal", "offset"});
      if (const json* v = find(k, "normal")) {
        out.clip_planes[i].normal.push_back({frame, normal_at(*v, member(pat, "normal"))});
      }
      if (const json* v = find(k, "offset")) {
        out.clip_planes[i].offset.push_back({frame, finite_float(*v, member(pat, "offset"))});
      }
    }
  }
  if (const json* boxes = find(j, "clip_boxes")) {
    const std::string at = member(path, "clip_boxes");
    array_at(*boxes, at);
    if (boxes->size() > pass.clipping.boxes.size()) {
      fail(at, "has " + std::to_string(boxes->size()) + " entries but the pass has " +
                   std::to_string(pass.clipping.boxes.size()) + " clip boxes");
    }
    if (out.clip_boxes.size() < boxes->size()) out.clip_boxes.resize(boxes->size());
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      const std::string bat = element(at, i);
      const json& k = object_at((*boxes)[i], bat);
      check_keys(k, bat, {"center", "size"});
      if (const json* v = find(k, "center")) {
        out.clip_boxes[i].center.push_back({frame, vec3(*v, member(bat, "center"))});
      }
      if (const json* v = find(k, "size")) {
        out.clip_boxes[i].size.push_back({frame, size_at(*v, member(bat, "size"))});
      }
    }
  }
}

}  // namespace volren::scene_detail
