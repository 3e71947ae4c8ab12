// Scene files (SPEC §14): a JSON description of image size, backend, camera, volumes and passes,
// read (SceneFile, load_scene, parse_scene) and written (scene_to_json, save_scene).
//
// Every key not in SPEC §14 or docs/parameters.md is an error, and every error is volren::Error
// whose argument is the key path, e.g. "passes[1].factors.emission" or "volumes.brain.dims"
// (category invalid_argument; io when a referenced file cannot be read). Relative file names are
// relative to the scene file's directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "volren/animation.hpp"
#include "volren/camera.hpp"
#include "volren/formats.hpp"
#include "volren/image_ops.hpp"
#include "volren/io.hpp"
#include "volren/pass.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace volren {

// --- Where a scene's volumes come from ---
//
// A loaded Volume holds samples, not the file entry that made them; the writer needs the entry.
// File names are kept as the scene file gives them (relative names relative to its directory).

/// {"raw": file, "dims": [x, y, z], "type": ..., "endian": ...}
struct RawSource {
  std::string file;
  Dims dims;
  SampleType type = SampleType::float32;
  Endian endian = Endian::little;
  friend bool operator==(const RawSource&, const RawSource&) = default;
};

/// {"constant": value}
struct ConstantSource {
  float value = 0.0f;
  friend bool operator==(const ConstantSource&, const ConstantSource&) = default;
};

enum class HgConvention { original, physical };

/// {"henyey_greenstein": {"size": n, "g": g, "convention": ...}} (henyey_greenstein or
/// henyey_greenstein_physical).
struct HenyeyGreensteinSource {
  int size = 64;
  float g = 0.8f;
  HgConvention convention = HgConvention::original;
  friend bool operator==(const HenyeyGreensteinSource&, const HenyeyGreensteinSource&) = default;
};

enum class PhantomChannel { anatomy, expression };

/// {"phantom": {"channel": ..., "size": [x, y, z], "seed": s}} (make_phantom).
struct PhantomSource {
  PhantomChannel channel = PhantomChannel::anatomy;
  Dims size = PhantomOptions{}.dims;
  std::uint32_t seed = PhantomOptions{}.seed;
  friend bool operator==(const PhantomSource&, const PhantomSource&) = default;
};

enum class FileFormat { hdf5, tiff, nrrd, nifti };

/// {"hdf5": file, "dataset": name}, {"tiff": file}, {"nrrd": file}, {"nifti": file}, each with
/// an optional "dims" the file must have (docs/formats.md).
struct FileSource {
  FileFormat format = FileFormat::hdf5;
  std::string file;
  /// HDF5 only: the dataset read (the file's only one when the scene names none).
  std::string dataset;
  std::optional<Dims> dims;
  /// "channel", "time" (TIFF, NIfTI), "index" (HDF5): which volume of the file
  /// (VolumePick; first_when_unset is never set here).
  VolumePick pick;
  friend bool operator==(const FileSource&, const FileSource&) = default;
};

using VolumeSource =
    std::variant<RawSource, ConstantSource, HenyeyGreensteinSource, PhantomSource, FileSource>;

struct Scene {
  int width = 0;
  int height = 0;
  Backend backend = Backend::automatic;
  /// "combine": how the passes make one image (docs/combine.md): "sum" (default) or
  /// "composite".
  PassCombine combine = PassCombine::sum;
  Camera camera;
  std::vector<Pass> passes;
  /// Every volume the file declares, by name. A name used in several roles or passes is one
  /// Volume object (E = A is uploaded once).
  std::map<std::string, Volume> volumes;
  /// The file entry of each volume, by the same names. The parser fills it; a volume made in
  /// memory needs one (e.g. a RawSource after write_raw) before the scene can be written.
  std::map<std::string, VolumeSource> sources;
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

/// A scene file parsed once: its JSON document, from which Scenes are built with or without one
/// of its "variants" (JSON merge patches, RFC 7386). Parsing checks the JSON itself (syntax,
/// duplicate keys), that the scene is an object and that "variants" is an object of objects;
/// everything else is checked by scene(). Errors of a SceneFile made by load() name the file:
/// Error(category, path, "<key path>: <rule>").
class SceneFile {
 public:
  /// Reads and parses a scene file; relative paths resolve against its directory.
  static SceneFile load(const std::filesystem::path& path);
  /// Parses scene JSON text; relative paths resolve against `base_dir`.
  static SceneFile parse(std::string_view json_text, const std::filesystem::path& base_dir);

  SceneFile(SceneFile&&) noexcept;
  SceneFile& operator=(SceneFile&&) noexcept;
  ~SceneFile();

  /// The file's "backend" (not a variant's): Backend::automatic when absent. Front ends read
  /// it before choosing a renderer, and so a variant. A bad value is an Error naming "backend".
  Backend backend() const;
  /// The names in "variants", sorted.
  std::vector<std::string> variant_names() const;
  bool has_variant(std::string_view name) const;
  /// The variant applied when none is asked for: "cuda" when rendering on Backend::cuda and the
  /// scene has a "cuda" variant, else "" (none).
  std::string default_variant(Backend rendering_on) const;
  /// The Scene, with `variant` applied to a copy of the document first. "" and "none" apply
  /// none; a name the scene lacks is Error(invalid_argument, "variant") listing the ones it has.
  Scene scene(std::string_view variant = {}) const;

 private:
  struct Impl;
  explicit SceneFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// Reads and parses a scene file (no variant); relative paths resolve against its directory.
/// Errors name the key path only (SceneFile::load names the file too).
Scene load_scene(const std::filesystem::path& path);

/// Parses scene JSON text (no variant); relative paths resolve against `base_dir`.
Scene parse_scene(std::string_view json_text, const std::filesystem::path& base_dir);

/// The scene as scene-file JSON that parse_scene reads back into an equal Scene: volumes from
/// `sources`, masks as expressions (by name where a named mask is meant), lights at the top level
/// when every pass has the same, keyframe tracks as per-frame keyframes, camera rotations as
/// matrices, floats as the shortest decimals that read back as the same floats. A value is
/// written as it is (the parser checks it when the file is read), except what a file cannot
/// hold: a volume without a source or outside `volumes`, a threshold mask over such a volume,
/// a non-finite number, more than one mask in a pass. Those throw
/// Error(invalid_argument) naming the key path ("volumes.NAME", "passes[0].mask").
/// Variants and warnings are not written.
std::string scene_to_json(const Scene& scene);

/// Writes scene_to_json(scene) to `path` atomically (write_text_file). File names in `sources`
/// are written as they are: relative ones resolve against the directory of `path`.
void save_scene(const std::filesystem::path& path, const Scene& scene);

}  // namespace volren
