// Glue between the volume file formats (HDF5, TIFF, NRRD, NIfTI) and the rest of volren:
// the scene-file `volumes` entries for them (called from scene.cpp) and the helpers their
// readers and writers share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <new>
#include <nlohmann/json_fwd.hpp>
#include <optional>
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

/// Samples being read from `file`: the vector and its bytes, counted against the host-memory
/// limit from allocation until a Volume takes them over (to_volume), so that the buffers a
/// reader needs meanwhile (the library's own copy, a page before conversion) are checked with
/// these bytes held.
template <class T>
struct Samples {
  std::vector<T> data;
  HostMemoryReservation counted;

  T* begin() { return data.data(); }
  Volume to_volume(Dims dims) {
    Volume v = Volume::from_vector<T>(dims, std::move(data));
    counted.release();  // the volume counts them now
    return v;
  }
};

/// `count` samples for `file`, checked and counted (Samples); an allocation failure becomes
/// Error(out_of_host_memory) naming `file` (sizes come from file headers, which may be corrupt).
template <class T>
Samples<T> allocate_samples(const std::filesystem::path& file, std::size_t count) {
  HostMemoryReservation counted(count, sizeof(T), file.string());  // volren/limits.hpp
  try {
    return Samples<T>{std::vector<T>(count), std::move(counted)};
  } catch (const std::bad_alloc&) {
  } catch (const std::length_error&) {
  }
  throw_allocation_failure(file, count * sizeof(T));
}

// ---- sizes a file claims ------------------------------------------------------------------
//
// A header states how much data follows; before anything is allocated for it the readers
// compare that with what the file can hold: exactly the stored bytes for uncompressed data,
// and for deflate (zlib, gzip) data at most kMaxDeflateRatio times the compressed bytes. A
// corrupt or hostile header thus fails at once with the two numbers instead of allocating
// what it claims.

/// deflate's format bounds its expansion: a 258-byte match costs at least one bit of literal/
/// length code plus one of distance code, and the block headers more, which gives at most about
/// 1032:1 (zlib's own figure). 1100:1 leaves room for the stream headers of tiny inputs.
inline constexpr std::uint64_t kMaxDeflateRatio = 1100;

/// "96 bytes", "1.5 MiB (1572864 bytes)", "238.4 GiB (256000000000 bytes)".
std::string size_text(std::uint64_t bytes);

/// What a header claims: `what` as "4000x4000x4000 float32", and its bytes.
struct Claim {
  std::string what;
  std::uint64_t bytes = 0;
};

/// The claim of `count` samples of `sample_bytes` bytes described by `what`; throws
/// Error(io) naming `file` when the product overflows 64 bits.
Claim claim_of(const std::filesystem::path& file, std::string what, std::uint64_t count,
               std::uint64_t sample_bytes);

/// Throws Error(io, file, "claims <what>, <size>, but <holds> (truncated or corrupt)").
[[noreturn]] void fail_claim(const std::filesystem::path& file, const Claim& claim,
                             const std::string& holds);

/// Throws that error (fail_claim) when claim.bytes > capacity;
/// `holds` says where the capacity comes from ("holds 96 bytes of data after its header").
void check_claim(const std::filesystem::path& file, const Claim& claim, std::uint64_t capacity,
                 const std::string& holds);

/// `stored` * ratio without overflow (saturating at UINT64_MAX).
std::uint64_t times_ratio(std::uint64_t stored, std::uint64_t ratio);

/// The text check_claim's `holds` gets for compressed data: "holds 96 bytes of gzip data,
/// which expand to at most 105600 bytes (1100:1)".
std::string compressed_holds(std::uint64_t stored, const std::string& codec, std::uint64_t ratio);

/// Throws Error(io) naming `what` (the reader's file) unless `path` is a regular file: every
/// file a reader lets a library open is checked, since opening a FIFO blocks, a device can
/// stream forever and "-" means standard input to some of the libraries.
void require_data_file(const std::filesystem::path& file, const std::filesystem::path& path,
                       const std::string& role);

/// Spacing check shared by the readers: each of x, y, z finite and > 0, else {1, 1, 1} and a
/// warning naming `file` and where the values came from.
Vec3 usable_spacing(const std::filesystem::path& file, const std::string& source, double x,
                    double y, double z, std::vector<std::string>& warnings);

/// The warning every reader gives when it converts samples to float32.
std::string conversion_warning(const std::filesystem::path& file, const std::string& what,
                               const std::string& stored_type);

/// The index a VolumePick asks for on an axis of `extent` choices (`key` "channel", "time";
/// `choices` says what they are: "channels (ImageJ)"). Unset reads 0 when extent is 1 or
/// `first_when_unset`; otherwise, and when the value is >= extent, throws
/// Error(invalid_argument, key, ...) naming `file`, the extent and the valid range.
std::size_t picked_index(const std::filesystem::path& file, const std::optional<std::size_t>& value,
                         std::size_t extent, const std::string& key, const std::string& choices,
                         bool first_when_unset);

/// Thrown by readers and writers of a format this build lacks.
[[noreturn]] void throw_format_unavailable(const std::filesystem::path& file, const char* format,
                                           const char* package);

}  // namespace volren::io_detail
