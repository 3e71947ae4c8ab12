// The scene parser's two steps, shared by parse_scene and SceneFile: text -> JSON document
// (syntax, duplicate keys), then document -> Scene (every other rule of SPEC §14).
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string_view>

#include "volren/scene.hpp"

namespace volren::scene_detail {

/// How deep arrays and objects may nest in a scene file (the root object is level 1). A scene
/// needs about 10 (a pass's inline mask of masks); code that walks a document recursively
/// (merge patches, copies, the mask builder) then stays far from the stack's end.
inline constexpr std::size_t kMaxNesting = 64;

/// The JSON document of a scene file, read in time linear in the text. Invalid JSON, duplicate
/// keys and nesting deeper than kMaxNesting are Error(invalid_argument) naming "scene" (with line
/// and column) or the key path of the duplicate or of the container that nests too deep.
nlohmann::json parse_document(std::string_view json_text);

/// The Scene a document describes (its "variants" are checked, not applied); relative file
/// names resolve against `base_dir`.
Scene build_scene(const nlohmann::json& root, const std::filesystem::path& base_dir);

}  // namespace volren::scene_detail
