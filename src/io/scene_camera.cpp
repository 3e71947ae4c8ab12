// Camera orientations in scene files (see scene_camera.hpp).
#include "io/scene_camera.hpp"

#include <array>
#include <nlohmann/json.hpp>
#include <string_view>

#include "io/json_fields.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"

namespace volren::scene_detail {

using json_fields::fail;
using json_fields::find;
using json_fields::member;
using nlohmann::json;

namespace {

/// Runs `call` on a camera, naming the key of `path` for the parameter an Error names.
template <class F>
void at_keys(const std::string& path, F&& call) {
  try {
    call();
  } catch (const Error& e) {
    throw Error(e.category(), member(path, e.argument()), e.rule());
  }
}

}  // namespace

CameraOrientation parse_camera_orientation(const json& j, const std::string& path) {
  // The ways of giving an orientation, in the order a conflict is reported (the later key is
  // named); azimuth and elevation are one way.
  constexpr std::array<std::string_view, 5> kWays = {"rotate", "rotation", "view", "look_at",
                                                     "azimuth"};
  std::string_view first;
  for (std::string_view way : kWays) {
    std::string_view key = way;
    if (way == "azimuth" && !j.contains("azimuth")) key = "elevation";
    if (!j.contains(key)) continue;
    if (first.empty()) {
      first = key;
      continue;
    }
    const auto shown = [](std::string_view k) {
      if (k == "azimuth" || k == "elevation") return std::string("\"azimuth\"/\"elevation\"");
      std::string q(1, '"');
      q.append(k);
      q.push_back('"');
      return q;
    };
    fail(member(path, key),
         "give one orientation: \"rotate\", \"rotation\", \"view\", \"look_at\" or "
         "\"azimuth\"/\"elevation\", not both " +
             shown(first) + " and " + shown(key));
  }

  CameraOrientation out;
  if (first.empty()) return out;
  out.key = member(path, first);
  Camera camera;
  if (first == "rotate") {
    camera.rotation = json_fields::rotate_list(j["rotate"], out.key);
  } else if (first == "rotation") {
    camera.rotation = json_fields::mat3(j["rotation"], out.key);
  } else if (first == "view") {
    const CameraView view = parse_camera_view(json_fields::string_at(j["view"], out.key), out.key);
    camera.set_view(view);
  } else if (first == "look_at") {
    const json& l = json_fields::object_at(j["look_at"], out.key);
    json_fields::check_keys(l, out.key, {"eye", "target", "up"});
    const Vec3 eye =
        json_fields::vec3(json_fields::require(l, out.key, "eye"), member(out.key, "eye"));
    Vec3 target{0.0f, 0.0f, 0.0f};
    Vec3 up{0.0f, -1.0f, 0.0f};
    if (const json* v = find(l, "target"))
      target = json_fields::vec3(*v, member(out.key, "target"));
    if (const json* v = find(l, "up")) up = json_fields::vec3(*v, member(out.key, "up"));
    if (j.contains("distance")) {
      fail(member(path, "distance"),
           "\"look_at\" places the eye, which sets the distance (|eye|); give one of them");
    }
    at_keys(out.key, [&] { camera.look_at(eye, target, up); });
    out.distance = camera.distance;
  } else {
    double azimuth = 0.0, elevation = 0.0;
    if (const json* v = find(j, "azimuth"))
      azimuth = json_fields::number(*v, member(path, "azimuth"));
    if (const json* v = find(j, "elevation")) {
      elevation = json_fields::number(*v, member(path, "elevation"));
    }
    at_keys(path, [&] { camera.orbit(azimuth, elevation); });
  }
  out.rotation = camera.rotation;
  return out;
}

}  // namespace volren::scene_detail
