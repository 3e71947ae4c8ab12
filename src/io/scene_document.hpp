// The scene parser's two steps, shared by parse_scene and SceneFile: text -> JSON document
// (syntax, duplicate keys), then document -> Scene (every other rule of SPEC §14).
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string_view>

#include "volren/scene.hpp"

namespace volren::scene_detail {

/// The JSON document of a scene file. Invalid JSON and duplicate keys are Error(invalid_argument)
/// naming "scene" (with line and column) or the duplicate's key path.
nlohmann::json parse_document(std::string_view json_text);

/// The Scene a document describes (its "variants" are checked, not applied); relative file
/// names resolve against `base_dir`.
Scene build_scene(const nlohmann::json& root, const std::filesystem::path& base_dir);

}  // namespace volren::scene_detail
