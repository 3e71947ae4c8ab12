// Scene-file keys for clip planes and boxes (docs/clipping.md): the scene's and a pass's "clip"
// list, and the clip tracks of a pass keyframe. Errors are Error(invalid_argument) naming the
// key path, as in src/io/scene.cpp.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "volren/animation.hpp"
#include "volren/clipping.hpp"
#include "volren/pass.hpp"

namespace volren::scene_detail {

/// "clip": [{"plane": {"normal": [x, y, z], "offset": d | "point": [x, y, z]}, "units": u},
///          {"box": {"center": [...], "size": [...], "rotate": [[a, b, c], ...] |
///                   "rotation": rows}, "units": u}, ...], appended to `out` (planes and boxes
/// each in list order).
void parse_clip_list(const nlohmann::json& j, const std::string& path, Clipping& out);

/// The "clip_planes" and "clip_boxes" keys of a pass keyframe at `path` (if present):
/// [{"normal": [...], "offset": d}, ...] and [{"center": [...], "size": [...]}, ...], entry i
/// keying pass.clipping.planes[i] (boxes[i]); {} keys nothing.
void parse_clip_keys(const nlohmann::json& j, const std::string& path, int frame, const Pass& pass,
                     PassAnimation& out);

}  // namespace volren::scene_detail
