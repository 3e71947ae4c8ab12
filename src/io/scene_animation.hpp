// Scene-file keys for masks, stereo, animation, output options and variants (docs/animation.md,
// docs/stereo.md), parsed for src/io/scene.cpp with the same rules: unknown keys are errors and
// every error is Error(invalid_argument) whose argument is the key path.
#pragma once

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "volren/pass.hpp"
#include "volren/scene.hpp"
#include "volren/volume.hpp"

namespace volren::scene_detail {

/// Top-level keys handled here (scene.cpp accepts them and calls the functions below).
inline constexpr std::string_view kExtensionKeys[] = {"masks", "stereo", "animation", "output",
                                                      "variants"};

/// "masks": {"name": expression, ...}. An expression is exactly one of
///   {"threshold": {"volume": id, "above": 0.5}}, {"half_space": {"axis": "x", "side": "+",
///   "at": 0}}, {"union": [m, ...]}, {"intersect": [m, ...]}, {"subtract": [m, m, ...]},
/// where each m is a mask name or an inline expression.
std::map<std::string, Mask> parse_masks(const nlohmann::json& j,
                                        const std::map<std::string, Volume>& volumes);

/// A pass's "mask": {"mask": name | expression, "factors": {"emission": f, ...}} at `path`; the
/// names in it refer to `masks`.
MaskedFactors parse_pass_mask(const nlohmann::json& j, const std::string& path,
                              const std::map<std::string, Mask>& masks,
                              const std::map<std::string, Volume>& volumes);

/// "stereo", "animation", "output" and "variants" of `root`, after the passes are in `scene`.
void parse_scene_extensions(const nlohmann::json& root, Scene& scene);

}  // namespace volren::scene_detail
