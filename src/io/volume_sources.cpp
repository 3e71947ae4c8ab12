// Scene-file volume entries for the file formats, and helpers the format readers share.
#include "io/volume_sources.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/json_fields.hpp"
#include "volren/error.hpp"
#include "volren/scene.hpp"

namespace volren::io_detail {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- helpers shared by the readers and writers ---------------------------------------------

TemporaryOutput::TemporaryOutput(fs::path target) : target_(std::move(target)) {
  check_output_target(target_);
  temporary_ = create_temporary(target_, true);
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove(temporary_, ignored);
  }
}

void TemporaryOutput::commit() {
  rename_over(temporary_, target_);
  committed_ = true;
}

std::string dims_text(const Dims& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

Dims checked_dims(const fs::path& file, std::size_t nx, std::size_t ny, std::size_t nz) {
  const Dims dims{nx, ny, nz};
  if (nx == 0 || ny == 0 || nz == 0) {
    throw Error(ErrorCategory::invalid_argument, file.string(),
                "has dims " + dims_text(dims) + "; every extent must be >= 1");
  }
  try {
    (void)dims.count();
  } catch (const Error&) {
    throw Error(ErrorCategory::invalid_argument, file.string(),
                "has dims " + dims_text(dims) + ", whose voxel count overflows");
  }
  return dims;
}

void throw_allocation_failure(const fs::path& file, std::size_t bytes) {
  throw Error(ErrorCategory::out_of_host_memory, file.string(),
              "cannot allocate " + std::to_string(bytes) + " bytes for its samples");
}

std::string size_text(std::uint64_t bytes) {
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = static_cast<double>(bytes);
  int unit = -1;
  while (value >= 1024.0 && unit < 5) {
    value /= 1024.0;
    ++unit;
  }
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << value << ' ' << units[unit] << " (" << bytes << " bytes)";
  return s.str();
}

Claim claim_of(const fs::path& file, std::string what, std::uint64_t count,
               std::uint64_t sample_bytes) {
  if (sample_bytes != 0 && count > std::numeric_limits<std::uint64_t>::max() / sample_bytes) {
    throw Error(ErrorCategory::io, file.string(),
                "claims " + what + ", more bytes than 64 bits can count");
  }
  return {std::move(what), count * sample_bytes};
}

void fail_claim(const fs::path& file, const Claim& claim, const std::string& holds) {
  throw Error(ErrorCategory::io, file.string(),
              "claims " + claim.what + ", " + size_text(claim.bytes) + ", but " + holds +
                  " (truncated or corrupt)");
}

void check_claim(const fs::path& file, const Claim& claim, std::uint64_t capacity,
                 const std::string& holds) {
  if (claim.bytes > capacity) fail_claim(file, claim, holds);
}

std::uint64_t times_ratio(std::uint64_t stored, std::uint64_t ratio) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  return ratio != 0 && stored > max / ratio ? max : stored * ratio;
}

std::string compressed_holds(std::uint64_t stored, const std::string& codec, std::uint64_t ratio) {
  return "holds " + std::to_string(stored) + " bytes of " + codec +
         " data, which expand to at most " + std::to_string(times_ratio(stored, ratio)) +
         " bytes (" + std::to_string(ratio) + ":1)";
}

void require_data_file(const fs::path& file, const fs::path& path, const std::string& role) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    throw Error(ErrorCategory::io, file.string(), role + " " + path.string() + " does not exist");
  }
  if (!fs::is_regular_file(status)) {
    throw Error(ErrorCategory::io, file.string(),
                role + " " + path.string() + " is not a regular file");
  }
}

Vec3 usable_spacing(const fs::path& file, const std::string& source, double x, double y, double z,
                    std::vector<std::string>& warnings) {
  const auto ok = [](double v) {
    return std::isfinite(v) && v > 0.0 &&
           v <= static_cast<double>(std::numeric_limits<float>::max());
  };
  if (ok(x) && ok(y) && ok(z)) {
    return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
  }
  const auto text = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  warnings.push_back(file.string() + ": " + source + " (" + text(x) + ", " + text(y) + ", " +
                     text(z) +
                     ") is not a valid spacing (each must be finite and > 0); using "
                     "spacing 1, 1, 1");
  return {1.0f, 1.0f, 1.0f};
}

std::string conversion_warning(const fs::path& file, const std::string& what,
                               const std::string& stored_type) {
  return file.string() + ": " + what + " has " + stored_type +
         " samples; converted to float32 (values kept as numbers)";
}

std::size_t picked_index(const fs::path& file, const std::optional<std::size_t>& value,
                         std::size_t extent, const std::string& key, const std::string& choices,
                         bool first_when_unset) {
  const std::string range = extent == 1 ? "0" : "0.." + std::to_string(extent - 1);
  const std::string has = file.string() + " has " + std::to_string(extent) + " " + choices;
  if (!value) {
    if (extent <= 1 || first_when_unset) return 0;
    throw Error(ErrorCategory::invalid_argument, key,
                has + "; pick one with \"" + key + "\": " + range);
  }
  if (*value >= extent) {
    throw Error(ErrorCategory::invalid_argument, key,
                "must be in " + range + " (" + has + "), got " + std::to_string(*value));
  }
  return *value;
}

void throw_format_unavailable(const fs::path& file, const char* format, const char* package) {
  throw Error(ErrorCategory::unsupported, file.string(),
              std::string("this volren was built without ") + format + " support (install " +
                  package + " and reconfigure; see docs/formats.md)");
}

// ---- scene-file entries -----------------------------------------------------------------------

namespace {

using json_fields::element;
using json_fields::fail;
using json_fields::member;
using json_fields::string_at;

Dims dims_value(const json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 3) {
    fail(path, "expected [x, y, z] (3 integers >= 1), got " + json_fields::echo(j));
  }
  std::size_t d[3] = {};
  for (std::size_t i = 0; i < 3; ++i) {
    const json& v = j[i];
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() < 1 ||
        v.get<std::uint64_t>() > (std::uint64_t{1} << 31)) {
      fail(element(path, i), "must be an integer in [1, 2147483648], got " + json_fields::echo(v));
    }
    d[i] = static_cast<std::size_t>(v.get<std::uint64_t>());
  }
  return {d[0], d[1], d[2]};
}

// An index of a pick: an integer in [0, 2^31).
std::size_t pick_value(const json& j, const std::string& path) {
  return static_cast<std::size_t>(json_fields::integer(j, path, 0, (std::int64_t{1} << 31) - 1));
}

VolumePick pick_of(std::string_view kind, const json& j, const std::string& path) {
  VolumePick pick;
  if (const auto it = j.find("channel"); it != j.end()) {
    pick.channel = pick_value(*it, member(path, "channel"));
  }
  if (const auto it = j.find("time"); it != j.end()) {
    pick.time = pick_value(*it, member(path, "time"));
  }
  if (const auto it = j.find("index"); it != j.end()) {
    const std::string at = member(path, "index");
    const json& list = json_fields::array_at(*it, at);
    if (list.size() > 32)
      fail(at, "has " + std::to_string(list.size()) + " entries; HDF5 has at most 32 axes");
    pick.index.emplace();
    for (std::size_t i = 0; i < list.size(); ++i)
      pick.index->push_back(pick_value(list[i], element(at, i)));
  }
  (void)kind;
  return pick;
}

LoadedVolume read_entry(std::string_view kind, const fs::path& file, const json& j,
                        const std::string& path, std::string& dataset, const VolumePick& pick) {
  if (kind == "hdf5") {
    if (const auto it = j.find("dataset"); it != j.end()) {
      dataset = string_at(*it, member(path, "dataset"));
      if (dataset.empty()) fail(member(path, "dataset"), "dataset name is empty");
      if (dataset.size() > json_fields::kMaxFileNameBytes) {
        fail(member(path, "dataset"),
             "dataset name " + detail::quoted(dataset) + " is longer than " +
                 std::to_string(json_fields::kMaxFileNameBytes) + " bytes");
      }
    } else {
      // Convenient for single-dataset files (`volren lut OUT.h5`); ambiguous otherwise.
      const std::vector<std::string> names = list_hdf5_datasets(file);
      if (names.size() != 1) {
        std::string listed;
        for (const std::string& n : names) append_item(listed, ", ", n);
        fail(member(path, "dataset"), "required key is missing: " + file.string() + " holds " +
                                          std::to_string(names.size()) + " datasets" +
                                          (listed.empty() ? std::string() : " (" + listed + ")"));
      }
      dataset = names.front();
    }
    return read_hdf5(file, dataset, pick);
  }
  if (kind == "tiff") return read_tiff_stack(file, pick);
  if (kind == "nrrd") return read_nrrd(file);
  return read_nifti(file, pick);
}

}  // namespace

bool is_file_volume_kind(std::string_view key) {
  for (std::string_view k : kFileVolumeKinds) {
    if (k == key) return true;
  }
  return false;
}

LoadedVolume load_file_volume(const json& j, const std::string& path, const fs::path& base_dir,
                              FileSource& source) {
  std::string_view kind;
  for (std::string_view k : kFileVolumeKinds) {
    if (j.contains(k)) kind = k;
  }
  if (kind.empty()) fail(path, "names no file volume source");
  for (const auto& item : j.items()) {
    const std::string& key = item.key();
    // The keys that pick a volume (VolumePick): HDF5 by index, TIFF and NIfTI by channel/time.
    const bool picks = kind == "hdf5"   ? key == "index"
                       : kind == "nrrd" ? false
                                        : key == "channel" || key == "time";
    const bool known =
        key == kind || key == "dims" || picks || (kind == "hdf5" && key == "dataset");
    if (!known) {
      fail(member(path, key), "unknown key for a" + std::string(kind == "hdf5" ? "n " : " ") +
                                  std::string(kind) +
                                  " volume; expected one of: " + std::string(kind) +
                                  (kind == "hdf5"   ? ", dataset, index, dims"
                                   : kind == "nrrd" ? ", dims"
                                                    : ", channel, time, dims"));
    }
  }
  const std::string file_path = member(path, kind);
  const std::string name = json_fields::file_name(j[std::string(kind)], file_path);
  std::optional<Dims> expected;
  if (const auto it = j.find("dims"); it != j.end()) {
    expected = dims_value(*it, member(path, "dims"));
  }
  fs::path file(name);
  if (file.is_relative()) file = base_dir / file;

  const VolumePick pick = pick_of(kind, j, path);
  LoadedVolume loaded;
  std::string dataset;
  try {
    loaded = read_entry(kind, file, j, path, dataset, pick);
  } catch (const Error& e) {
    // Keep errors that already name a key of this entry; a pick's error names its key
    // ("channel", "index[0]"); otherwise prefix the file's key path.
    if (e.argument().rfind(path, 0) == 0) throw;
    for (const char* key : {"channel", "time", "index"}) {
      const std::string& a = e.argument();
      if (a == key || (a.rfind(std::string(key) + "[", 0) == 0)) {
        throw Error(e.category(), path + "." + a, e.rule());
      }
    }
    throw Error(e.category(), file_path, e.what());
  }
  if (expected && !(*expected == loaded.volume.dims())) {
    fail(member(path, "dims"), file.string() + " has dims " + dims_text(loaded.volume.dims()) +
                                   " (x, y, z), but the scene says " + dims_text(*expected));
  }
  source.format = kind == "hdf5"   ? FileFormat::hdf5
                  : kind == "tiff" ? FileFormat::tiff
                  : kind == "nrrd" ? FileFormat::nrrd
                                   : FileFormat::nifti;
  source.file = name;
  source.dataset = std::move(dataset);
  source.dims = expected;
  source.pick = pick;
  return loaded;
}

}  // namespace volren::io_detail
