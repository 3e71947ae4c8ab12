// Glue between the volume file formats (HDF5, TIFF, NRRD, NIfTI) and the rest of volren:
// the scene-file `volumes` entries for them (called from scene.cpp) and the helpers their
// readers and writers share.
#pragma once

#include <cstddef>
#include <filesystem>
#include <new>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "volren/formats.hpp"
#include "volren/limits.hpp"
#include "volren/volume.hpp"

namespace volren {
struct FileSource;
}

namespace volren::io_detail {

/// Scene-file volume kinds handled here: {"hdf5": file, "dataset": name}, {"tiff": file},
/// {"nrrd": file}, {"nifti": file}, each with an optional "dims" [x, y, z] to assert.
inline constexpr std::string_view kFileVolumeKinds[] = {"hdf5", "tiff", "nrrd", "nifti"};
bool is_file_volume_kind(std::string_view key);

/// Loads the entry `j` (an object holding exactly one of kFileVolumeKinds) found at key path
/// `path` ("volumes.brain") and sets `source` to what the entry says (with the HDF5 dataset
/// that was read). Relative file names resolve against `base_dir`. Errors name the key path and
/// the file.
LoadedVolume load_file_volume(const nlohmann::json& j, const std::string& path,
                              const std::filesystem::path& base_dir, FileSource& source);

/// Output through libraries that open files by name (libhdf5, libtiff, teem): they write
/// temporary(), a name next to the target that keeps its extension (libraries pick compression
/// by it), and commit() renames it over the target. Until then the target is untouched, and
/// an uncommitted temporary is removed on destruction.
class TemporaryOutput {
 public:
  /// Throws Error(io) naming `target` when it cannot be an output file (check_output_target).
  explicit TemporaryOutput(std::filesystem::path target);
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temporary() const { return temporary_; }
  /// Renames the temporary over the target; throws Error(io) on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temporary_;
  bool committed_ = false;
};

/// Appends `item` to a `separator`-separated list.
inline void append_item(std::string& list, const char* separator, const std::string& item) {
  if (!list.empty()) list += separator;
  list += item;
}

/// "4x3x2".
std::string dims_text(const Dims& dims);

/// Dims from a file's extents; throws Error(invalid_argument) naming `file` when an extent is
/// 0 or the voxel count overflows.
Dims checked_dims(const std::filesystem::path& file, std::size_t nx, std::size_t ny,
                  std::size_t nz);

/// Error(out_of_host_memory) naming `file` and the size.
[[noreturn]] void throw_allocation_failure(const std::filesystem::path& file, std::size_t bytes);

/// A vector of `count` values, turning an allocation failure into Error(out_of_host_memory)
/// naming `file` (sizes come from file headers, which may be corrupt).
template <class T>
std::vector<T> allocate_samples(const std::filesystem::path& file, std::size_t count) {
  check_host_allocation(count, sizeof(T), file.string());  // volren/limits.hpp
  try {
    return std::vector<T>(count);
  } catch (const std::bad_alloc&) {
  } catch (const std::length_error&) {
  }
  throw_allocation_failure(file, count * sizeof(T));
}

/// Spacing check shared by the readers: each of x, y, z finite and > 0, else {1, 1, 1} and a
/// warning naming `file` and where the values came from.
Vec3 usable_spacing(const std::filesystem::path& file, const std::string& source, double x,
                    double y, double z, std::vector<std::string>& warnings);

/// The warning every reader gives when it converts samples to float32.
std::string conversion_warning(const std::filesystem::path& file, const std::string& what,
                               const std::string& stored_type);

/// Thrown by readers and writers of a format this build lacks.
[[noreturn]] void throw_format_unavailable(const std::filesystem::path& file, const char* format,
                                           const char* package);

}  // namespace volren::io_detail
