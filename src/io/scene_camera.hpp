// A camera's orientation as scene files give it (docs/parameters.md, docs/conventions.md): one
// of "rotate", "rotation", "view", "look_at" or "azimuth"/"elevation", read the same way for
// the scene's "camera" and for each of its animation's camera keyframes.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "volren/math.hpp"

namespace volren::scene_detail {

struct CameraOrientation {
  std::optional<Mat3> rotation;   ///< absent when the object gives no orientation key
  std::optional<float> distance;  ///< set by "look_at" (|eye|)
  std::string key;                ///< the key path that gave the rotation ("camera.view")
};

/// The orientation keys of the object `j` at `path` (a "camera" or a camera keyframe), through
/// the Camera calls (rotate, set_view, orbit, look_at); more than one of them, or "look_at" with
/// "distance", fails naming the second key. The caller checks the object's other keys.
CameraOrientation parse_camera_orientation(const nlohmann::json& j, const std::string& path);

}  // namespace volren::scene_detail
