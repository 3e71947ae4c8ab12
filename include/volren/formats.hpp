// Volume file formats: HDF5, TIFF stacks, NRRD, NIfTI-1/2, and float TIFF images.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "volren/image.hpp"
#include "volren/math.hpp"
#include "volren/volume.hpp"

namespace volren {

/// Which volume to read from a file that holds several (docs/formats.md, "Picking a volume").
/// The same names are the scene-file keys. A pick on an axis of extent 1 may be left unset;
/// on a longer axis it is required, and a missing or out-of-range pick is
/// Error(invalid_argument) naming the key and the valid range ("channel: must be in 0..1").
struct VolumePick {
  /// "channel": an ImageJ hyperstack's channel (c), a sample of RGB(A) TIFF pages, or a NIfTI
  /// image's dim[5] component.
  std::optional<std::size_t> channel;
  /// "time": an ImageJ hyperstack's frame (t) or a NIfTI image's dim[4] time point.
  std::optional<std::size_t> time;
  /// "index": HDF5 only, one index for each axis before the last three (nz, ny, nx), in the
  /// dataset's order: shape (4, 2, nz, ny, nx) takes [t, c] with t < 4, c < 2.
  std::optional<std::vector<std::size_t>> index;
  /// For describing files (`volren info`): an unset pick reads index 0 instead of failing.
  bool first_when_unset = false;
  friend bool operator==(const VolumePick&, const VolumePick&) = default;
};

/// Where the spacing of one axis came from.
enum class SpacingSource {
  file,     ///< stated by the file
  assumed,  ///< not in the file; taken from another axis (TIFF z = x, see spacing_note)
  none,     ///< not in the file; 1
};
/// "file", "assumed", "none".
const char* to_string(SpacingSource source) noexcept;

/// What a file holds beyond the one volume read, and how each part is picked (VolumePick).
struct FileLayout {
  /// "TIFF stack", "ImageJ hyperstack", "TIFF slices", "NIfTI", "HDF5", "NRRD".
  std::string kind;
  /// The stored shape in the file's own order and words: {"c", 2}, {"z", 5}, {"t", 3} for an
  /// ImageJ hyperstack; {"x", 128}, ..., {"t", 2} for NIfTI; HDF5 axes are "axis0".. with the
  /// last three "z", "y", "x".
  std::vector<std::pair<std::string, std::size_t>> shape;
  std::size_t channels = 1;              ///< choices for VolumePick::channel
  std::size_t times = 1;                 ///< choices for VolumePick::time
  std::vector<std::size_t> extra_axes;   ///< HDF5: extents of the axes VolumePick::index picks
  std::size_t samples_per_pixel = 1;     ///< TIFF: samples per pixel (3 for RGB pages)
  std::size_t pages = 0;                 ///< TIFF: pages in the file (or slice files)
  std::vector<std::string> slice_files;  ///< TIFF slices: the files, in z order
  /// The pick that was read, each axis the file has set (unset picks of extent-1 axes read 0).
  VolumePick picked;
};

/// A volume read from a file with the spacing the file records (x, y, z;
/// {1, 1, 1} when it records none) and any conversion warnings.
struct LoadedVolume {
  Volume volume = Volume::constant(0.0f);  // Volume has no empty state
  Vec3 spacing{1.0f, 1.0f, 1.0f};
  std::vector<std::string> warnings;
  /// The sample type as the file stores it ("uint8", "int16", "float64", ...); differs from
  /// to_string(volume.type()) when the reader converted the samples to float32.
  std::string stored_type;
  /// True when the file states the spacing of at least one axis (attribute, resolution tags,
  /// header field); spacing_source says which.
  bool spacing_from_file = false;
  /// Per axis (x, y, z): where `spacing` came from.
  std::array<SpacingSource, 3> spacing_source{SpacingSource::none, SpacingSource::none,
                                              SpacingSource::none};
  /// Why an axis is `assumed` ("no z spacing in the file; z = x"); empty otherwise.
  std::string spacing_note;
  /// Where the file's spacing comes from ("pixdim", "element_size_um", "resolution tags").
  std::string spacing_origin;
  /// The spacing as the file states it, in file_unit (NIfTI pixdim 2 2 2 with unit "mm" while
  /// `spacing` is 2000 2000 2000 µm); empty file_unit when the file names no unit.
  Vec3 file_spacing{1.0f, 1.0f, 1.0f};
  std::string file_unit;
  /// What the file holds and how to pick each part.
  FileLayout layout;
  /// Facts about the file that volren does not apply (NIfTI qform/sform orientation).
  std::vector<std::string> notes;
};

/// HDF5 dataset (float32/uint8/uint16 kept; other numeric types converted to
/// float32 with a warning). Spacing from the `element_size_um` attribute, which
/// is stored (z, y, x). The dataset's HDF5 shape (nz, ny, nx) maps to dims (nx, ny, nz).
/// Datasets with more than three axes need VolumePick::index for the leading ones.
LoadedVolume read_hdf5(const std::filesystem::path& path, const std::string& dataset,
                       const VolumePick& pick = {});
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

/// Multi-page TIFF: page k is z = k. 8/16-bit unsigned and 32-bit float kept; uint32, signed
/// and 64-bit float converted to float32 with a warning. All pages must have the same size and
/// type. Spacing x, y from XResolution/YResolution; z from ImageJ's `spacing=` in
/// ImageDescription, else z = x, marked assumed (see docs/formats.md for units).
/// ImageJ hyperstacks (channels=, frames=; pages in czt order) take pick.channel and pick.time,
/// RGB(A) pages pick.channel (the sample). `path` may also name a folder (its .tif/.tiff files)
/// or a pattern with * and ? in its last component ("slices/img_*.tif"): one 2-D TIFF per z
/// slice, sorted in natural number order (img_2 before img_10), all of one size and type.
LoadedVolume read_tiff_stack(const std::filesystem::path& path, const VolumePick& pick = {});
/// The slice files a folder or pattern names, in z order (natural number order); Error(io) when
/// none match. For a plain file, that file.
std::vector<std::filesystem::path> tiff_slice_files(const std::filesystem::path& path);
/// NRRD (.nrrd, or .nhdr with detached data) of 1-3 axes through teem; spacing from the axis
/// spacings or the lengths of the space directions.
LoadedVolume read_nrrd(const std::filesystem::path& path);
/// NIfTI-1 or NIfTI-2 (.nii, .nii.gz, .hdr/.img) through libnifti2; spacing = |pixdim[1..3]|
/// in micrometres when xyzt_units states a unit (file_spacing/file_unit keep the header's).
/// scl_slope/scl_inter are applied. dim[4] (time) takes pick.time, dim[5] pick.channel; the
/// qform/sform orientation is reported in `notes`, not applied.
LoadedVolume read_nifti(const std::filesystem::path& path, const VolumePick& pick = {});

/// 32-bit float RGBA TIFF of an image (linear, unnormalized).
void write_tiff_float(const std::filesystem::path& path, const Image& image);

/// Multi-page TIFF, one page per z slice (page 0 = z 0, row 0 = y 0), in the volume's own
/// type; spacing as XResolution/YResolution (pixels per unit) and ImageJ's `spacing=`.
void write_tiff_stack(const std::filesystem::path& path, const Volume& volume,
                      const Vec3* spacing_xyz = nullptr);

/// NRRD with an attached header (a .nrrd file), raw or gzip encoding, axis spacings when given.
void write_nrrd(const std::filesystem::path& path, const Volume& volume,
                const Vec3* spacing_xyz = nullptr, bool gzip = false);

/// `volren info`: what a volume file (HDF5, TIFF stack or slices, NRRD, NIfTI, by extension)
/// holds, how to pick each part in a scene file, and the volume at the first pick with its
/// dims, stored type, spacing (with sources and the file's units) and value range. `dataset`
/// (HDF5 only) limits the report to one dataset. Text for people, or with `json` the object
/// docs/formats.md documents. Readers' warnings are appended to `warnings`.
std::string describe_volume_file(const std::filesystem::path& path, const std::string& dataset,
                                 bool json, std::vector<std::string>& warnings);

/// A volume file's format as its name says: the extension, in any case (.h5 .hdf5 .he5 .hdf,
/// .tif .tiff, .nrrd .nhdr, .nii .nii.gz .hdr, .raw); `unknown` for any other name. Only the
/// name is looked at (a folder of TIFF slices is the caller's to recognise).
enum class VolumeFileFormat { hdf5, tiff, nrrd, nifti, raw, unknown };
VolumeFileFormat volume_file_format(const std::filesystem::path& path);

/// Formats this build can read (each needs its library at build time; see docs/formats.md).
bool have_hdf5() noexcept;
bool have_tiff() noexcept;
bool have_nrrd() noexcept;
bool have_nifti() noexcept;

}  // namespace volren
