// HDF5 volumes through the libhdf5 C API: the case-study file layout of SPEC §13 (datasets of
// shape (nz, ny, nx), attribute element_size_um stored z, y, x).
//
// Before a dataset is read, its claimed size (shape x type) is compared with the storage the
// file has for it (volume_sources.hpp): contiguous and compact data exactly, chunked data with
// the deflate bound, external raw files exactly. Every other file libhdf5 would open for a read
// (external raw files, targets of external links) must be a regular file.
//
// libhdf5 prints its error stack to stderr by default; every entry point here silences that
// for its duration (restoring the caller's setting afterwards) and turns failures into
// volren::Error carrying HDF5's own description. One mutex serializes volren's HDF5 calls, as
// Debian's serial libhdf5 is not thread-safe.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_HDF5

#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace volren {

namespace fs = std::filesystem;

namespace {

std::mutex& hdf5_mutex() {
  static std::mutex m;
  return m;
}

// Silences the automatic error printing while an entry point runs and holds the lock.
class Hdf5Call {
 public:
  Hdf5Call() : lock_(hdf5_mutex()) {
    H5Eget_auto2(H5E_DEFAULT, &saved_func_, &saved_data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Hdf5Call() {
    H5Eclear2(H5E_DEFAULT);
    H5Eset_auto2(H5E_DEFAULT, saved_func_, saved_data_);
  }
  Hdf5Call(const Hdf5Call&) = delete;
  Hdf5Call& operator=(const Hdf5Call&) = delete;

 private:
  std::lock_guard<std::mutex> lock_;
  H5E_auto2_t saved_func_ = nullptr;
  void* saved_data_ = nullptr;
};

// The outermost and innermost descriptions on the error stack ("unable to open file:
// truncated file: eof = 1024, ..."); the innermost says what is actually wrong.
std::string hdf5_reason() {
  struct Walk {
    std::string first, last;
  } walk;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* data) -> herr_t {
        auto* w = static_cast<Walk*>(data);
        if (e->desc != nullptr && e->desc[0] != '\0') {
          if (w->first.empty()) w->first = e->desc;
          w->last = e->desc;
        }
        return 0;
      },
      &walk);
  H5Eclear2(H5E_DEFAULT);
  if (walk.first.empty()) return "HDF5 gave no reason";
  return walk.first == walk.last ? walk.first : walk.first + ": " + walk.last;
}

[[noreturn]] void fail(ErrorCategory category, const fs::path& file, const std::string& what) {
  throw Error(category, file.string(), what);
}

[[noreturn]] void fail_hdf5(const fs::path& file, const std::string& what) {
  fail(ErrorCategory::io, file, what + " (" + hdf5_reason() + ")");
}

// Owns one HDF5 identifier.
class Id {
 public:
  using Close = herr_t (*)(hid_t);
  Id() = default;
  Id(hid_t id, Close close) : id_(id), close_(close) {}
  ~Id() { reset(); }
  Id(Id&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), close_(o.close_) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      close_ = o.close_;
    }
    return *this;
  }
  bool valid() const { return id_ >= 0; }
  hid_t get() const { return id_; }
  /// Closes now and reports whether closing succeeded (a file's final flush happens here).
  bool close() {
    const hid_t id = std::exchange(id_, H5I_INVALID_HID);
    return id < 0 || close_(id) >= 0;
  }

 private:
  void reset() {
    if (id_ >= 0) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Close close_ = nullptr;
};

std::string absolute_name(const std::string& name) {
  return !name.empty() && name.front() == '/' ? name : "/" + name;
}

Id open_file(const fs::path& path) {
  io_detail::require_readable_file(path);
  const htri_t is_hdf5 = H5Fis_hdf5(path.string().c_str());
  if (is_hdf5 == 0) fail(ErrorCategory::io, path, "is not an HDF5 file");
  Id file(H5Fopen(path.string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) fail_hdf5(path, "cannot open as HDF5");
  return file;
}

// Names of the datasets below `group` (hard links only, so the walk cannot loop forever
// through soft links; depth-capped against hard-link cycles).
void collect_datasets(hid_t group, const std::string& prefix, int depth,
                      std::vector<std::string>& out) {
  H5G_info_t info;
  if (depth > 32 || H5Gget_info(group, &info) < 0) return;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) continue;
    std::string name(static_cast<std::size_t>(size), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1,
                       H5P_DEFAULT);
    H5L_info_t link;
    if (H5Lget_info(group, name.c_str(), &link, H5P_DEFAULT) < 0 || link.type != H5L_TYPE_HARD) {
      continue;
    }
    Id object(H5Oopen(group, name.c_str(), H5P_DEFAULT), H5Oclose);
    if (!object.valid()) continue;
    const std::string full = prefix + "/" + name;
    const H5I_type_t type = H5Iget_type(object.get());
    if (type == H5I_DATASET) out.push_back(full);
    if (type == H5I_GROUP) collect_datasets(object.get(), full, depth + 1, out);
  }
  H5Eclear2(H5E_DEFAULT);
}

std::vector<std::string> datasets_in(hid_t file) {
  std::vector<std::string> names;
  collect_datasets(file, "", 0, names);
  return names;
}

std::string names_text(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const std::string& n : names) io_detail::append_item(out, ", ", n);
  return out;
}

// Link access for reading by name: an external link makes libhdf5 open another file, which
// is refused unless every place libhdf5 looks for it (H5F_prefix_open_file: the name as
// given, the HDF5_EXT_PREFIX directories, the parent file's directory, the working directory)
// holds a regular file or nothing.
class LinkAccess {
 public:
  explicit LinkAccess(const fs::path& path) : path_(path) {
    lapl_ = Id(H5Pcreate(H5P_LINK_ACCESS), H5Pclose);
    if (!lapl_.valid() || H5Pset_elink_cb(lapl_.get(), &LinkAccess::check, this) < 0) {
      fail_hdf5(path, "cannot prepare link access");
    }
  }
  hid_t get() const { return lapl_.get(); }
  /// Throws the refusal of an external link target, if the last call made one.
  void rethrow() {
    if (refused_) {
      H5Eclear2(H5E_DEFAULT);
      const Error e = *refused_;
      refused_.reset();
      throw e;
    }
  }

 private:
  static herr_t check(const char* parent, const char*, const char* child, const char*, unsigned*,
                      hid_t, void* self) {
    auto* access = static_cast<LinkAccess*>(self);
    try {
      const fs::path target(child);
      const fs::path base = target.filename();
      const fs::path parent_dir = fs::path(parent).parent_path();
      std::vector<fs::path> candidates{target};
      if (const char* env = std::getenv("HDF5_EXT_PREFIX"); env != nullptr) {
        std::string list(env);
        for (std::size_t start = 0; start <= list.size();) {
          std::size_t end = list.find(':', start);
          if (end == std::string::npos) end = list.size();
          std::string prefix = list.substr(start, end - start);
          if (prefix.rfind("${ORIGIN}", 0) == 0) prefix = parent_dir.string() + prefix.substr(9);
          if (!prefix.empty()) candidates.push_back(fs::path(prefix) / base);
          start = end + 1;
        }
      }
      candidates.push_back(parent_dir / base);
      candidates.push_back(base);
      std::error_code ec;
      candidates.push_back(fs::weakly_canonical(parent, ec).parent_path() / base);
      for (const fs::path& c : candidates) {
        const fs::file_status status = fs::status(c, ec);
        if (!ec && fs::exists(status) && !fs::is_regular_file(status)) {
          throw Error(ErrorCategory::io, access->path_.string(),
                      "external link to " + std::string(child) + " leads to " + c.string() +
                          ", which is not a regular file");
        }
      }
    } catch (const Error& e) {
      access->refused_ = e;
      return -1;
    } catch (...) {  // nothing may unwind through libhdf5's C frames
      access->refused_ = Error(ErrorCategory::out_of_host_memory, access->path_.string(),
                               "cannot check the target of an external link");
      return -1;
    }
    return 0;
  }

  fs::path path_;
  Id lapl_;
  std::optional<Error> refused_;
};

// Opens `name` (a dataset, or with `any_object` a group too), naming the first missing
// component when it does not exist.
Id open_object(hid_t file, const fs::path& path, const std::string& name, bool any_object) {
  LinkAccess links(path);
  const std::string full = absolute_name(name);
  if (full != "/") {
    std::size_t pos = 0;
    while (pos != std::string::npos) {
      pos = full.find('/', pos + 1);
      const std::string prefix = full.substr(0, pos);
      if (prefix.size() <= 1 || prefix.back() == '/') continue;
      const htri_t exists = H5Lexists(file, prefix.c_str(), links.get());
      links.rethrow();
      if (exists <= 0) {
        H5Eclear2(H5E_DEFAULT);
        std::string rule =
            "has no " + std::string(any_object ? "object" : "dataset") + " \"" + full + "\"";
        if (prefix != full) rule += " (no \"" + prefix + "\")";
        fail(ErrorCategory::invalid_argument, path,
             rule + "; datasets in the file: " + names_text(datasets_in(file)));
      }
    }
  }
  Id object(H5Oopen(file, full.c_str(), links.get()), H5Oclose);
  links.rethrow();
  if (!object.valid()) fail_hdf5(path, "cannot open \"" + full + "\"");
  if (!any_object && H5Iget_type(object.get()) != H5I_DATASET) {
    fail(ErrorCategory::invalid_argument, path,
         "\"" + full + "\" is a group, not a dataset; datasets in the file: " +
             names_text(datasets_in(file)));
  }
  return object;
}

std::string type_name(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const std::size_t bits = H5Tget_size(type) * 8;
  switch (cls) {
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_FLOAT:
      return "float" + std::to_string(bits);
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_BITFIELD:
      return "bitfield";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_REFERENCE:
      return "reference";
    case H5T_VLEN:
      return "variable-length";
    case H5T_ARRAY:
      return "array";
    default:
      return "unknown";
  }
}

// Reads the attribute as doubles, or returns false when `object` has no attribute `name`.
bool read_attribute(hid_t object, const fs::path& path, const std::string& object_name,
                    const std::string& name, std::vector<double>& values) {
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) fail_hdf5(path, "cannot look up attribute \"" + name + "\"");
  if (exists == 0) return false;
  Id attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attr.valid()) fail_hdf5(path, "cannot open attribute \"" + name + "\"");
  Id type(H5Aget_type(attr.get()), H5Tclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
    fail(ErrorCategory::unsupported, path,
         "attribute \"" + name + "\" of \"" + object_name + "\" has type " + type_name(type.get()) +
             "; expected numbers");
  }
  Id space(H5Aget_space(attr.get()), H5Sclose);
  const hssize_t count = H5Sget_simple_extent_npoints(space.get());
  if (count < 0) fail_hdf5(path, "cannot get the size of attribute \"" + name + "\"");
  values.assign(static_cast<std::size_t>(count), 0.0);
  if (count > 0 && H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
    fail_hdf5(path, "cannot read attribute \"" + name + "\"");
  }
  return true;
}

// The file that holds `object` (it differs from the one opened when an external link led
// elsewhere).
fs::path file_of(hid_t object, const fs::path& path) {
  const ssize_t size = H5Fget_name(object, nullptr, 0);
  if (size <= 0) return path;
  std::string name(static_cast<std::size_t>(size), '\0');
  H5Fget_name(object, name.data(), name.size() + 1);
  return name;
}

std::uint64_t size_of_file(const fs::path& path, const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) fail(ErrorCategory::io, path, "cannot get the size of " + file.string());
  return size;
}

// Where libhdf5 looks for an external raw data file (H5D__build_file_prefix): relative names
// after the dataset's external-file prefix, else HDF5_EXTFILE_PREFIX, else the working
// directory; "${ORIGIN}" is the HDF5 file's directory.
fs::path external_file_path(hid_t dataset, const fs::path& hdf5_file, const std::string& name) {
  if (fs::path(name).is_absolute()) return name;
  std::string prefix;
  Id dapl(H5Dget_access_plist(dataset), H5Pclose);
  if (dapl.valid()) {
    const ssize_t size = H5Pget_efile_prefix(dapl.get(), nullptr, 0);
    if (size > 0) {
      prefix.assign(static_cast<std::size_t>(size), '\0');
      H5Pget_efile_prefix(dapl.get(), prefix.data(), prefix.size() + 1);
    }
  }
  if (prefix.empty()) {
    if (const char* env = std::getenv("HDF5_EXTFILE_PREFIX"); env != nullptr) prefix = env;
  }
  if (prefix.rfind("${ORIGIN}", 0) == 0) {
    prefix = hdf5_file.parent_path().string() + prefix.substr(9);
  }
  return prefix.empty() ? fs::path(name) : fs::path(prefix) / name;
}

// Compares what the dataset claims with the storage the file has for it, and checks the
// external files it would read. Returns the bytes of the buffer libhdf5 decodes a filtered
// chunk into while it reads (0 when there is none).
std::uint64_t check_storage(hid_t dataset, const fs::path& path, const std::string& what,
                            const io_detail::Claim& claim, std::uint64_t type_size) {
  Id dcpl(H5Dget_create_plist(dataset), H5Pclose);
  if (!dcpl.valid()) fail_hdf5(path, "cannot get the storage layout of " + what);
  const fs::path file = file_of(dataset, path);
  const int externals = H5Pget_external_count(dcpl.get());
  if (externals > 0) {
    std::uint64_t capacity = 0;
    for (int i = 0; i < externals; ++i) {
      char name[4096] = {};
      off_t offset = 0;
      hsize_t size = 0;
      if (H5Pget_external(dcpl.get(), static_cast<unsigned>(i), sizeof name - 1, name, &offset,
                          &size) < 0) {
        fail_hdf5(path, "cannot get external file " + std::to_string(i) + " of " + what);
      }
      const fs::path external = external_file_path(dataset, file, name);
      io_detail::require_data_file(path, external, what + " external file");
      const std::uint64_t bytes = size_of_file(path, external);
      const std::uint64_t start = offset > 0 ? static_cast<std::uint64_t>(offset) : 0;
      const std::uint64_t there = bytes > start ? bytes - start : 0;
      capacity += size == H5F_UNLIMITED ? there : std::min<std::uint64_t>(size, there);
    }
    io_detail::check_claim(
        path, claim, capacity,
        (externals == 1 ? std::string("its external file holds ")
                        : "its " + std::to_string(externals) + " external files hold ") +
            std::to_string(capacity) + " bytes for " + what);
    return 0;
  }
  const hsize_t stored = H5Dget_storage_size(dataset);
  switch (H5Pget_layout(dcpl.get())) {
    case H5D_COMPACT:
      io_detail::check_claim(path, claim, stored,
                             "holds " + std::to_string(stored) + " bytes for " + what);
      return 0;
    case H5D_CONTIGUOUS: {
      const haddr_t at = H5Dget_offset(dataset);
      H5Eclear2(H5E_DEFAULT);
      if (at == HADDR_UNDEF || stored == 0) {
        io_detail::check_claim(path, claim, 0, "stores no data for " + what + " (never written)");
        return 0;
      }
      io_detail::check_claim(path, claim, stored,
                             "holds " + std::to_string(stored) + " bytes for " + what);
      const std::uint64_t bytes = size_of_file(path, file);
      io_detail::check_claim(path, claim, bytes > at ? bytes - at : 0,
                             "is " + std::to_string(bytes) + " bytes long, and " + what +
                                 " starts at byte " + std::to_string(at));
      return 0;
    }
    case H5D_CHUNKED: {
      // Filters may compress (deflate: bounded) and chunks never written read as the fill
      // value: either way a dataset needs storage for at least 1/kMaxDeflateRatio of its claim.
      const std::uint64_t ratio = io_detail::kMaxDeflateRatio;
      io_detail::check_claim(path, claim, io_detail::times_ratio(stored, ratio),
                             "its chunks hold " + std::to_string(stored) + " bytes for " + what +
                                 ", which decode to at most " +
                                 std::to_string(io_detail::times_ratio(stored, ratio)) +
                                 " bytes (" + std::to_string(ratio) + ":1)");
      // Filtered chunks are decoded into a buffer of libhdf5's own (unfiltered ones larger than
      // its 1 MiB chunk cache are read straight into the volume).
      if (H5Pget_nfilters(dcpl.get()) <= 0) return 0;
      hsize_t chunk[H5S_MAX_RANK] = {};
      const int rank = H5Pget_chunk(dcpl.get(), H5S_MAX_RANK, chunk);
      std::uint64_t bytes = type_size;
      for (int i = 0; i < rank; ++i) bytes = io_detail::times_ratio(bytes, chunk[i]);
      return bytes;
    }
    default:
      fail(ErrorCategory::unsupported, path,
           what +
               " is a virtual dataset (mapped from other datasets); volren reads contiguous, "
               "chunked, compact and external-file datasets");
  }
}

// The part of a dataset read: everything (file_space invalid), or one (nz, ny, nx) block of a
// dataset with more axes, selected in file_space, with memory_space its 3-D shape.
struct Selection {
  Id file_space;
  Id memory_space;
};

template <class T>
Volume read_samples(hid_t dataset, hid_t memory_type, const fs::path& path, Dims dims,
                    const std::string& name, std::uint64_t chunk_bytes,
                    const Selection& selection) {
  io_detail::Samples<T> data = io_detail::allocate_samples<T>(path, dims.count());
  // libhdf5 decodes one chunk at a time into a buffer of its own.
  HostMemoryReservation chunk(static_cast<std::size_t>(chunk_bytes), path.string());
  const bool part = selection.file_space.valid();
  if (H5Dread(dataset, memory_type, part ? selection.memory_space.get() : H5S_ALL,
              part ? selection.file_space.get() : H5S_ALL, H5P_DEFAULT, data.begin()) < 0) {
    fail_hdf5(path, "cannot read dataset \"" + name + "\" (file truncated or corrupt?)");
  }
  chunk.release();
  return data.to_volume(dims);
}

LoadedVolume read_dataset(hid_t file, const fs::path& path, const std::string& dataset_name,
                          const VolumePick& pick) {
  if (dataset_name.empty()) {
    fail(ErrorCategory::invalid_argument, path,
         "no dataset name given; datasets in the file: " + names_text(datasets_in(file)));
  }
  const std::string name = absolute_name(dataset_name);
  Id dataset = open_object(file, path, name, false);
  const std::string what = "dataset \"" + name + "\"";

  Id space(H5Dget_space(dataset.get()), H5Sclose);
  if (!space.valid()) fail_hdf5(path, "cannot get the shape of " + what);
  if (H5Sget_simple_extent_type(space.get()) != H5S_SIMPLE) {
    fail(ErrorCategory::unsupported, path, what + " is a scalar or empty, not an array");
  }
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > H5S_MAX_RANK) fail_hdf5(path, "cannot get the rank of " + what);
  std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  // Shape (..., nz, ny, nx); each leading axis is picked by an entry of pick.index.
  std::string shape_text;
  for (hsize_t s : shape) io_detail::append_item(shape_text, ", ", std::to_string(s));
  const auto axis = [&](int from_end) -> std::size_t {
    return from_end < rank ? static_cast<std::size_t>(shape[rank - 1 - from_end]) : 1;
  };
  const Dims dims = io_detail::checked_dims(path, axis(0), axis(1), axis(2));
  LoadedVolume out;
  FileLayout& layout = out.layout;
  layout.kind = "HDF5";
  const int extra = std::max(0, rank - 3);
  for (int i = 0; i < rank; ++i) {
    const int from_end = rank - 1 - i;
    layout.shape.push_back({from_end == 0   ? "x"
                            : from_end == 1 ? "y"
                            : from_end == 2 ? "z"
                                            : "axis" + std::to_string(i),
                            static_cast<std::size_t>(shape[static_cast<std::size_t>(i)])});
  }
  for (int i = 0; i < extra; ++i) {
    layout.extra_axes.push_back(static_cast<std::size_t>(shape[static_cast<std::size_t>(i)]));
  }
  if (pick.channel || pick.time) {
    throw Error(ErrorCategory::invalid_argument, pick.channel ? "channel" : "time",
                path.string() +
                    ": HDF5 datasets are picked by \"index\" (one entry per axis "
                    "before nz, ny, nx), not \"channel\" or \"time\"");
  }
  std::vector<std::size_t> index;
  if (pick.index) {
    if (pick.index->size() != static_cast<std::size_t>(extra)) {
      throw Error(ErrorCategory::invalid_argument, "index",
                  "must have " + std::to_string(extra) +
                      " entries (one per axis before nz, ny, "
                      "nx) for " +
                      what + " of " + path.string() + " of shape (" + shape_text + "), got " +
                      std::to_string(pick.index->size()));
    }
    index = *pick.index;
  } else {
    index.assign(static_cast<std::size_t>(extra), 0);
  }
  for (int i = 0; i < extra; ++i) {
    const std::size_t n = layout.extra_axes[static_cast<std::size_t>(i)];
    const std::string key = "index[" + std::to_string(i) + "]";
    if (!pick.index && n > 1 && !pick.first_when_unset) {
      std::string range;
      for (std::size_t e : layout.extra_axes) {
        io_detail::append_item(range, ", ", e == 1 ? "0" : "0.." + std::to_string(e - 1));
      }
      throw Error(ErrorCategory::invalid_argument, "index",
                  path.string() + " " + what + " has shape (" + shape_text + "); pick the (nz, " +
                      "ny, nx) block with \"index\": [" + range + "]");
    }
    io_detail::picked_index(path, index[static_cast<std::size_t>(i)], n, key,
                            "entries on axis " + std::to_string(i) + " of " + what, false);
  }
  if (extra > 0) layout.picked.index = index;
  Selection selection;
  if (extra > 0) {
    std::vector<hsize_t> start(static_cast<std::size_t>(rank), 0);
    std::vector<hsize_t> count(shape.begin(), shape.end());
    for (int i = 0; i < extra; ++i) {
      start[static_cast<std::size_t>(i)] = index[static_cast<std::size_t>(i)];
      count[static_cast<std::size_t>(i)] = 1;
    }
    selection.file_space = Id(H5Scopy(space.get()), H5Sclose);
    const hsize_t block[3] = {dims.z, dims.y, dims.x};
    selection.memory_space = Id(H5Screate_simple(3, block, nullptr), H5Sclose);
    if (!selection.file_space.valid() || !selection.memory_space.valid() ||
        H5Sselect_hyperslab(selection.file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                            count.data(), nullptr) < 0) {
      fail_hdf5(path, "cannot select a block of " + what);
    }
  }

  Id type(H5Dget_type(dataset.get()), H5Tclose);
  if (!type.valid()) fail_hdf5(path, "cannot get the type of " + what);
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  out.stored_type = type_name(type.get());
  if (cls != H5T_INTEGER && cls != H5T_FLOAT) {
    fail(ErrorCategory::unsupported, path,
         what + " has type " + out.stored_type +
             "; expected numbers (float32, uint8 and uint16 are kept, other numeric types "
             "are converted to float32)");
  }
  // The whole dataset's claim: its storage is laid out for every block, not the one read.
  std::uint64_t all = 1;
  for (hsize_t e : shape) all = io_detail::times_ratio(all, e);
  std::string claimed;
  for (auto it = shape.rbegin(); it != shape.rend(); ++it) {
    io_detail::append_item(claimed, "x", std::to_string(*it));
  }
  const io_detail::Claim claim =
      io_detail::claim_of(path, claimed + " " + out.stored_type, all, size);
  const std::uint64_t chunk = check_storage(dataset.get(), path, what, claim, size);
  if (cls == H5T_FLOAT && size == 4) {
    out.volume =
        read_samples<float>(dataset.get(), H5T_NATIVE_FLOAT, path, dims, name, chunk, selection);
  } else if (cls == H5T_INTEGER && size == 1 && H5Tget_sign(type.get()) == H5T_SGN_NONE) {
    out.volume = read_samples<std::uint8_t>(dataset.get(), H5T_NATIVE_UINT8, path, dims, name,
                                            chunk, selection);
  } else if (cls == H5T_INTEGER && size == 2 && H5Tget_sign(type.get()) == H5T_SGN_NONE) {
    out.volume = read_samples<std::uint16_t>(dataset.get(), H5T_NATIVE_UINT16, path, dims, name,
                                             chunk, selection);
  } else {
    // libhdf5 converts any numeric type to native float while reading.
    out.volume =
        read_samples<float>(dataset.get(), H5T_NATIVE_FLOAT, path, dims, name, chunk, selection);
    out.warnings.push_back(io_detail::conversion_warning(path, what, out.stored_type));
  }

  std::vector<double> size_um;
  out.spacing_origin = "element_size_um";
  if (read_attribute(dataset.get(), path, name, "element_size_um", size_um)) {
    if (size_um.size() == 3) {
      const std::size_t warnings_before = out.warnings.size();
      out.spacing = io_detail::usable_spacing(path, what + " attribute element_size_um (x, y, z)",
                                              size_um[2], size_um[1], size_um[0], out.warnings);
      out.spacing_from_file = true;
      if (out.warnings.size() == warnings_before) {
        out.spacing_source = {SpacingSource::file, SpacingSource::file, SpacingSource::file};
        out.file_spacing = out.spacing;
        out.file_unit = "um";
      }
    } else {
      out.warnings.push_back(path.string() + ": " + what + " attribute element_size_um has " +
                             std::to_string(size_um.size()) +
                             " values; expected 3 (z, y, x); using spacing 1, 1, 1");
    }
  }
  return out;
}

hid_t file_type_of(SampleType type) {
  switch (type) {
    case SampleType::float32:
      return H5T_IEEE_F32LE;
    case SampleType::uint16:
      return H5T_STD_U16LE;
    case SampleType::uint8:
      return H5T_STD_U8LE;
  }
  return H5T_IEEE_F32LE;
}

hid_t memory_type_of(SampleType type) {
  switch (type) {
    case SampleType::float32:
      return H5T_NATIVE_FLOAT;
    case SampleType::uint16:
      return H5T_NATIVE_UINT16;
    case SampleType::uint8:
      return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_FLOAT;
}

void check_dataset_name(const fs::path& path, const std::string& name) {
  if (name.empty() || name == "/") {
    fail(ErrorCategory::invalid_argument, path, "dataset name \"" + name + "\" is empty");
  }
  if (name.back() == '/' || name.find("//") != std::string::npos) {
    fail(ErrorCategory::invalid_argument, path,
         "dataset name \"" + name + "\" has an empty path component");
  }
}

void check_spacing(const fs::path& path, const std::string& name, const Vec3& s) {
  for (float v : {s.x, s.y, s.z}) {
    if (!(std::isfinite(v) && v > 0.0f)) {
      fail(ErrorCategory::invalid_argument, path,
           "spacing of dataset \"" + name + "\" must be finite and > 0 on every axis");
    }
  }
}

// The dataset `name` of `file` when it has the volume's shape (nz, ny, nx) and sample type,
// else an invalid Id.
Id same_shape_dataset(hid_t file, const std::string& name, const Volume& volume) {
  Id dataset(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) return {};
  Id space(H5Dget_space(dataset.get()), H5Sclose);
  Id type(H5Dget_type(dataset.get()), H5Tclose);
  hsize_t shape[3] = {};
  const Dims d = volume.dims();
  if (!space.valid() || !type.valid() || H5Sget_simple_extent_ndims(space.get()) != 3 ||
      H5Sget_simple_extent_dims(space.get(), shape, nullptr) != 3 || shape[0] != d.z ||
      shape[1] != d.y || shape[2] != d.x ||
      H5Tequal(type.get(), file_type_of(volume.type())) <= 0) {
    return {};
  }
  return dataset;
}

// Adds one dataset to an open file; what happens to an object already at its path is
// `existing`'s (formats.hpp). A group is never replaced: H5Ldelete would take every dataset in
// it along.
void add_dataset(hid_t file, const fs::path& path, const std::string& dataset_name,
                 const Volume& volume, const Vec3* spacing, Hdf5Existing existing) {
  const std::string name = absolute_name(dataset_name);
  check_dataset_name(path, name);
  if (spacing != nullptr) check_spacing(path, name, *spacing);
  Id dataset;
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0) {
    Id object(H5Oopen(file, name.c_str(), H5P_DEFAULT), H5Oclose);
    const H5I_type_t kind = object.valid() ? H5Iget_type(object.get()) : H5I_BADID;
    if (kind != H5I_DATASET) {
      fail(ErrorCategory::invalid_argument, path,
           "\"" + name + "\" is " + (kind == H5I_GROUP ? "a group" : "not a dataset") +
               " in the file; writing a dataset there would delete it and everything in it");
    }
    object.close();
    if (existing == Hdf5Existing::write_into) {
      dataset = same_shape_dataset(file, name, volume);
      if (!dataset.valid()) {
        fail(ErrorCategory::invalid_argument, path,
             "dataset \"" + name + "\" exists with another shape or sample type than the " +
                 io_detail::dims_text(volume.dims()) + " " + to_string(volume.type()) +
                 " volume; values are written into an existing dataset only when both match "
                 "(replace it to change them)");
      }
      // Its element_size_um is written anew below when a spacing is given.
      if (spacing != nullptr && H5Aexists(dataset.get(), "element_size_um") > 0 &&
          H5Adelete(dataset.get(), "element_size_um") < 0) {
        fail_hdf5(path, "cannot replace attribute element_size_um of \"" + name + "\"");
      }
    } else if (H5Ldelete(file, name.c_str(), H5P_DEFAULT) < 0) {
      // The old data's space is not reclaimed (HDF5 cannot shrink files); h5repack can.
      fail_hdf5(path, "cannot replace dataset \"" + name + "\"");
    }
  }
  H5Eclear2(H5E_DEFAULT);
  if (!dataset.valid()) {
    const Dims d = volume.dims();
    const hsize_t shape[3] = {d.z, d.y, d.x};
    Id space(H5Screate_simple(3, shape, nullptr), H5Sclose);
    Id link_props(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
    if (!space.valid() || !link_props.valid() ||
        H5Pset_create_intermediate_group(link_props.get(), 1) < 0) {
      fail_hdf5(path, "cannot prepare dataset \"" + name + "\"");
    }
    dataset = Id(H5Dcreate2(file, name.c_str(), file_type_of(volume.type()), space.get(),
                            link_props.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
    if (!dataset.valid()) fail_hdf5(path, "cannot create dataset \"" + name + "\"");
  }
  if (H5Dwrite(dataset.get(), memory_type_of(volume.type()), H5S_ALL, H5S_ALL, H5P_DEFAULT,
               volume.data()) < 0) {
    fail_hdf5(path, "cannot write dataset \"" + name + "\"");
  }
  if (spacing != nullptr) {
    const hsize_t three = 3;
    const float zyx[3] = {spacing->z, spacing->y, spacing->x};
    Id attr_space(H5Screate_simple(1, &three, nullptr), H5Sclose);
    Id attr(H5Acreate2(dataset.get(), "element_size_um", H5T_IEEE_F32LE, attr_space.get(),
                       H5P_DEFAULT, H5P_DEFAULT),
            H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), H5T_NATIVE_FLOAT, zyx) < 0) {
      fail_hdf5(path, "cannot write attribute element_size_um of \"" + name + "\"");
    }
  }
  if (!dataset.close()) fail_hdf5(path, "cannot write dataset \"" + name + "\"");
}

void close_file(Id& file, const fs::path& path) {
  if (!file.close()) fail_hdf5(path, "cannot finish writing");
}

}  // namespace

bool have_hdf5() noexcept { return true; }

LoadedVolume read_hdf5(const fs::path& path, const std::string& dataset, const VolumePick& pick) {
  Hdf5Call call;
  Id file = open_file(path);
  return read_dataset(file.get(), path, dataset, pick);
}

std::vector<double> read_hdf5_attribute(const fs::path& path, const std::string& object,
                                        const std::string& name) {
  Hdf5Call call;
  Id file = open_file(path);
  Id obj = open_object(file.get(), path, object.empty() ? "/" : object, true);
  std::vector<double> values;
  if (!read_attribute(obj.get(), path, absolute_name(object), name, values)) {
    fail(ErrorCategory::invalid_argument, path,
         "\"" + absolute_name(object) + "\" has no attribute \"" + name + "\"");
  }
  return values;
}

std::vector<std::string> list_hdf5_datasets(const fs::path& path) {
  Hdf5Call call;
  Id file = open_file(path);
  return datasets_in(file.get());
}

void write_hdf5(const fs::path& path, const std::string& dataset, const Volume& volume,
                const Vec3* spacing_xyz, Hdf5Existing existing) {
  Hdf5Call call;
  io_detail::TemporaryOutput out(path);
  std::error_code ec;
  Id file;
  if (fs::exists(path, ec)) {
    // Add to a copy, so a failure leaves the original as it was.
    if (H5Fis_hdf5(path.string().c_str()) <= 0) {
      fail(ErrorCategory::io, path, "exists and is not an HDF5 file; not adding a dataset to it");
    }
    fs::copy_file(path, out.temporary(), fs::copy_options::overwrite_existing, ec);
    if (ec)
      fail(ErrorCategory::io, path,
           "cannot copy to " + out.temporary().string() + " (" + ec.message() + ")");
    file = Id(H5Fopen(out.temporary().string().c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  } else {
    file = Id(H5Fcreate(out.temporary().string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
              H5Fclose);
  }
  if (!file.valid()) fail_hdf5(path, "cannot open for writing");
  add_dataset(file.get(), path, dataset, volume, spacing_xyz, existing);
  close_file(file, path);
  out.commit();
}

void write_hdf5(const fs::path& path, const std::vector<Hdf5Dataset>& datasets) {
  Hdf5Call call;
  io_detail::TemporaryOutput out(path);
  Id file(H5Fcreate(out.temporary().string().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
          H5Fclose);
  if (!file.valid()) fail_hdf5(path, "cannot create");
  for (const Hdf5Dataset& d : datasets) {
    add_dataset(file.get(), path, d.name, d.volume, d.spacing_xyz ? &*d.spacing_xyz : nullptr,
                Hdf5Existing::replace);
  }
  close_file(file, path);
  out.commit();
}

}  // namespace volren

#else  // !VOLREN_HAVE_HDF5

namespace volren {

bool have_hdf5() noexcept { return false; }

LoadedVolume read_hdf5(const std::filesystem::path& path, const std::string&, const VolumePick&) {
  io_detail::throw_format_unavailable(path, "HDF5", "libhdf5-dev");
}
std::vector<double> read_hdf5_attribute(const std::filesystem::path& path, const std::string&,
                                        const std::string&) {
  io_detail::throw_format_unavailable(path, "HDF5", "libhdf5-dev");
}
std::vector<std::string> list_hdf5_datasets(const std::filesystem::path& path) {
  io_detail::throw_format_unavailable(path, "HDF5", "libhdf5-dev");
}
void write_hdf5(const std::filesystem::path& path, const std::string&, const Volume&, const Vec3*,
                Hdf5Existing) {
  io_detail::throw_format_unavailable(path, "HDF5", "libhdf5-dev");
}
void write_hdf5(const std::filesystem::path& path, const std::vector<Hdf5Dataset>&) {
  io_detail::throw_format_unavailable(path, "HDF5", "libhdf5-dev");
}

}  // namespace volren

#endif
