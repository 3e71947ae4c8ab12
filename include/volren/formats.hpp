// Volume file formats: HDF5, TIFF stacks, NRRD, NIfTI-1/2, and float TIFF images.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "volren/image.hpp"
#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren {

/// A volume read from a file with the spacing the file records (x, y, z;
/// {1, 1, 1} when it records none) and any conversion warnings.
struct LoadedVolume {
  Volume volume = Volume::constant(0.0f);  // Volume has no empty state
  Vec3 spacing{1.0f, 1.0f, 1.0f};
  std::vector<std::string> warnings;
  /// The sample type as the file stores it ("uint8", "int16", "float64", ...); differs from
  /// to_string(volume.type()) when the reader converted the samples to float32.
  std::string stored_type;
  /// True when the file states the spacing (attribute, resolution tags, header field).
  bool spacing_from_file = false;
};

/// HDF5 dataset (float32/uint8/uint16 kept; other numeric types converted to
/// float32 with a warning). Spacing from the `element_size_um` attribute, which
/// is stored (z, y, x). The dataset's HDF5 shape (nz, ny, nx) maps to dims (nx, ny, nz).
LoadedVolume read_hdf5(const std::filesystem::path& path, const std::string& dataset);
/// A numeric attribute of a dataset or group, as doubles in stored order.
std::vector<double> read_hdf5_attribute(const std::filesystem::path& path,
                                        const std::string& object, const std::string& name);
/// Names of all datasets in the file ("/anatomy/average_brain", ...).
std::vector<std::string> list_hdf5_datasets(const std::filesystem::path& path);
/// What write_hdf5 does when the file already has an object at the dataset's path. A group is
/// never replaced (that would delete every dataset in it): Error(invalid_argument) naming the
/// path, whatever is asked.
enum class Hdf5Existing {
  /// As MATLAB's h5write: the values are written into the existing dataset when it has the
  /// volume's shape and sample type (its attributes are kept; element_size_um is rewritten
  /// when a spacing is given); any other dataset there is Error(invalid_argument).
  write_into,
  /// The existing dataset is deleted and written anew with the volume's shape, type and
  /// attributes.
  replace,
};

/// Writes (or adds to) an HDF5 file: dataset with shape (nz, ny, nx) and, when
/// given, the element_size_um attribute (z, y, x). An object already at the dataset's path is
/// handled as `existing` says.
void write_hdf5(const std::filesystem::path& path, const std::string& dataset, const Volume& volume,
                const Vec3* spacing_xyz = nullptr,
                Hdf5Existing existing = Hdf5Existing::write_into);

/// One dataset of a new HDF5 file.
struct Hdf5Dataset {
  std::string name;  ///< absolute path ("/expression/3A10"); groups are created as needed
  Volume volume;
  std::optional<Vec3> spacing_xyz;  ///< written as element_size_um (z, y, x) when set
};
/// Writes a new HDF5 file holding exactly `datasets` (replacing any file at `path`).
void write_hdf5(const std::filesystem::path& path, const std::vector<Hdf5Dataset>& datasets);

/// Multi-page single-channel TIFF: page k is z = k. 8/16-bit unsigned and 32-bit float kept;
/// uint32, signed and 64-bit float converted to float32 with a warning. All pages must have the
/// same size and type. Spacing x, y from XResolution/YResolution; z from ImageJ's `spacing=`
/// in ImageDescription, else z = x (see docs/formats.md for units).
LoadedVolume read_tiff_stack(const std::filesystem::path& path);
/// NRRD (.nrrd, or .nhdr with detached data) of 1-3 axes through teem; spacing from the axis
/// spacings or the lengths of the space directions.
LoadedVolume read_nrrd(const std::filesystem::path& path);
/// NIfTI-1 or NIfTI-2 (.nii, .nii.gz, .hdr/.img) through libnifti2; spacing = |pixdim[1..3]|
/// in micrometres when xyzt_units states a unit. scl_slope/scl_inter are applied.
LoadedVolume read_nifti(const std::filesystem::path& path);

/// 32-bit float RGBA TIFF of an image (linear, unnormalized).
void write_tiff_float(const std::filesystem::path& path, const Image& image);

/// Multi-page TIFF, one page per z slice (page 0 = z 0, row 0 = y 0), in the volume's own
/// type; spacing as XResolution/YResolution (pixels per unit) and ImageJ's `spacing=`.
void write_tiff_stack(const std::filesystem::path& path, const Volume& volume,
                      const Vec3* spacing_xyz = nullptr);

/// NRRD with an attached header (a .nrrd file), raw or gzip encoding, axis spacings when given.
void write_nrrd(const std::filesystem::path& path, const Volume& volume,
                const Vec3* spacing_xyz = nullptr, bool gzip = false);

/// Formats this build can read (each needs its library at build time; see docs/formats.md).
bool have_hdf5() noexcept;
bool have_tiff() noexcept;
bool have_nrrd() noexcept;
bool have_nifti() noexcept;

}  // namespace volren
