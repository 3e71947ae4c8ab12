// Scene files (SPEC §14): a JSON description of image size, backend, camera, volumes and passes.
//
// Every key not in SPEC §14 is an error, and every error is volren::Error whose argument is the
// key path, e.g. "passes[1].factors.emission" or "volumes.brain.dims" (category invalid_argument;
// io when a referenced file cannot be read). Relative file names are relative to the scene
// file's directory.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "volren/animation.hpp"
#include "volren/camera.hpp"
#include "volren/image_ops.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace volren {

struct Scene {
  int width = 0;
  int height = 0;
  Backend backend = Backend::automatic;
  Camera camera;
  std::vector<Pass> passes;
  /// Every volume the file declares, by name. A name used in several roles or passes is one
  /// Volume object (E = A is uploaded once).
  std::map<std::string, Volume> volumes;
  /// Notes from loading volumes (e.g. samples converted to float32); front ends print them.
  std::vector<std::string> warnings;
  /// "masks": named mask expressions; passes use them through their "mask" key.
  std::map<std::string, Mask> masks;
  /// "stereo": every image is a stereo image (SPEC §8; docs/stereo.md).
  std::optional<StereoOptions> stereo;
  /// "animation": frame count, per-frame rotation, keyframes (docs/animation.md).
  std::optional<Animation> animation;
  /// "output": normalization, sqrt/gamma, complement, movie fps, PNG frames (docs/animation.md).
  /// Without the key: normalize "image", or "sequence" for an animated scene.
  OutputOptions output;
};

/// Reads and parses a scene file; relative paths resolve against its directory.
Scene load_scene(const std::filesystem::path& path);

/// Parses scene JSON text; relative paths resolve against `base_dir`.
Scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir);

}  // namespace volren
