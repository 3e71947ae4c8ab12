// NIfTI-1 and NIfTI-2 volumes through libnifti2 (nifti_clib): .nii, .nii.gz and .hdr/.img
// pairs, either byte order (the library swaps to native while reading).
//
// libnifti2 repairs what it dislikes in a header without saying so (a dim[k] <= 0 becomes 1, a
// vox_offset below the header's end becomes 348, pixdim NaN becomes 1) and prints some of its
// refusals to stderr whatever its debug level. So the reader reads the header bytes itself
// (libnifti2's own structs and byte swapping), checks them, and hands libnifti2 only headers it
// accepts; the dims, offset and spacing come from those bytes. The claimed data size is
// compared with the data file before libnifti2 allocates it (volume_sources.hpp).
//
// libnifti2 prints diagnostics unless its global debug level is 0, which this reader sets;
// one mutex serializes volren's calls.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/limits.hpp"

#if VOLREN_HAVE_NIFTI

#include <nifti2_io.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace volren {

namespace fs = std::filesystem;

namespace {

std::mutex& nifti_mutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(ErrorCategory category, const fs::path& file, const std::string& what) {
  throw Error(category, file.string(), what);
}

struct ImageFree {
  void operator()(nifti_image* n) const { nifti_image_free(n); }
};
using ImagePtr = std::unique_ptr<nifti_image, ImageFree>;

std::string type_name(int datatype) {
  switch (datatype) {
    case DT_UINT8:
      return "uint8";
    case DT_INT8:
      return "int8";
    case DT_UINT16:
      return "uint16";
    case DT_INT16:
      return "int16";
    case DT_UINT32:
      return "uint32";
    case DT_INT32:
      return "int32";
    case DT_UINT64:
      return "uint64";
    case DT_INT64:
      return "int64";
    case DT_FLOAT32:
      return "float32";
    case DT_FLOAT64:
      return "float64";
    default:
      return nifti_datatype_string(datatype);
  }
}

template <class T>
void to_float(const void* in, std::size_t count, double slope, double inter, float* out) {
  const T* p = static_cast<const T*>(in);
  for (std::size_t i = 0; i < count; ++i) {
    out[i] = static_cast<float>(slope * static_cast<double>(p[i]) + inter);
  }
}

bool convert(int datatype, const void* in, std::size_t count, double slope, double inter,
             float* out) {
  switch (datatype) {
    case DT_UINT8:
      to_float<std::uint8_t>(in, count, slope, inter, out);
      return true;
    case DT_INT8:
      to_float<std::int8_t>(in, count, slope, inter, out);
      return true;
    case DT_UINT16:
      to_float<std::uint16_t>(in, count, slope, inter, out);
      return true;
    case DT_INT16:
      to_float<std::int16_t>(in, count, slope, inter, out);
      return true;
    case DT_UINT32:
      to_float<std::uint32_t>(in, count, slope, inter, out);
      return true;
    case DT_INT32:
      to_float<std::int32_t>(in, count, slope, inter, out);
      return true;
    case DT_UINT64:
      to_float<std::uint64_t>(in, count, slope, inter, out);
      return true;
    case DT_INT64:
      to_float<std::int64_t>(in, count, slope, inter, out);
      return true;
    case DT_FLOAT32:
      to_float<float>(in, count, slope, inter, out);
      return true;
    case DT_FLOAT64:
      to_float<double>(in, count, slope, inter, out);
      return true;
    default:
      return false;
  }
}

bool is_gzipped(const std::string& name) {
  return name.size() >= 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
}

// Why nifti_image_read(path, 1) failed when the header alone reads fine and the sizes fit.
[[noreturn]] void fail_data(const fs::path& path, const nifti_image& header) {
  const std::uint64_t need =
      static_cast<std::uint64_t>(header.nvox) * static_cast<std::uint64_t>(header.nbyper);
  fail(ErrorCategory::io, path,
       "cannot read its " + std::to_string(need) + " bytes of voxel data (truncated or corrupt)");
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// libnifti2 looks for a header and an image file next to the name it is given (x.img names
// x.hdr; x names x.nii, x.hdr, ...), opening each candidate to see whether it exists: every
// such sibling that exists must be a regular file.
void check_siblings(const fs::path& path) {
  std::string base = path.string();
  for (const char* ext : {".gz", ".nii", ".hdr", ".img", ".nia"}) {
    const std::size_t n = std::string(ext).size();
    if (base.size() > n && lower(base.substr(base.size() - n)) == ext) {
      base.erase(base.size() - n);
    }
  }
  for (const char* ext : {".nii", ".hdr", ".img", ".nia", ".NII", ".HDR", ".IMG", ".NIA"}) {
    for (const char* gz : {"", ".gz"}) {
      const fs::path candidate = base + ext + gz;
      std::error_code ec;
      if (fs::exists(fs::symlink_status(candidate, ec))) {
        io_detail::require_data_file(path, candidate, "file");
      }
    }
  }
}

// A header as the file has it, in native byte order.
struct RawHeader {
  int version = 0;  // 1 (NIfTI-1 or ANALYZE 7.5) or 2
  std::int64_t dim[8] = {};
  int datatype = 0;
  double pixdim[8] = {};
  double vox_offset = 0.0;  // NIfTI-1 stores a float
  int xyzt_units = 0;
  bool single_file = false;  // magic n+1 / n+2: data in the same file after the header
  std::size_t header_bytes = 0;
};

RawHeader read_raw_header(const fs::path& path, const std::string& header_file) {
  gzFile f = gzopen(header_file.c_str(), "rb");  // reads plain files as they are
  if (f == nullptr) fail(ErrorCategory::io, path, "cannot open its header " + header_file);
  union {
    nifti_1_header n1;
    nifti_2_header n2;
    unsigned char bytes[sizeof(nifti_2_header)];
  } h{};
  const int got = gzread(f, h.bytes, sizeof h.bytes);
  gzclose(f);
  std::int32_t size = 0;
  std::memcpy(&size, h.bytes, 4);
  std::int32_t swapped_size = size;
  nifti_swap_4bytes(1, &swapped_size);
  RawHeader r;
  if (size == 348 || swapped_size == 348) {
    r.version = 1;
    r.header_bytes = sizeof(nifti_1_header);
  } else if (size == 540 || swapped_size == 540) {
    r.version = 2;
    r.header_bytes = sizeof(nifti_2_header);
  }
  if (r.version == 0 || got < static_cast<int>(r.header_bytes)) {
    fail(ErrorCategory::io, path, "is not a NIfTI-1/NIfTI-2 file, or its header is damaged");
  }
  if (size != 348 && size != 540) swap_nifti_header(h.bytes, r.version);
  if (r.version == 1) {
    const nifti_1_header& n = h.n1;
    for (int i = 0; i < 8; ++i) r.dim[i] = n.dim[i];
    for (int i = 0; i < 8; ++i) r.pixdim[i] = n.pixdim[i];
    r.datatype = n.datatype;
    r.vox_offset = n.vox_offset;
    r.xyzt_units = n.xyzt_units;
    r.single_file = std::memcmp(n.magic, "n+1", 4) == 0;
  } else {
    const nifti_2_header& n = h.n2;
    for (int i = 0; i < 8; ++i) r.dim[i] = n.dim[i];
    for (int i = 0; i < 8; ++i) r.pixdim[i] = n.pixdim[i];
    r.datatype = n.datatype;
    r.vox_offset = static_cast<double>(n.vox_offset);
    r.xyzt_units = n.xyzt_units;
    r.single_file = std::memcmp(n.magic, "n+2", 4) == 0;
  }
  return r;
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// dim, datatype and vox_offset as the NIfTI standard has them; libnifti2 would repair them.
void check_header(const fs::path& path, const RawHeader& h) {
  if (h.dim[0] < 1 || h.dim[0] > 7) {
    fail(ErrorCategory::invalid_argument, path,
         "has dim[0] = " + std::to_string(h.dim[0]) + "; must be 1 to 7 (the number of axes)");
  }
  std::string dims_list;
  for (int i = 1; i <= 7; ++i) {
    io_detail::append_item(dims_list, " ", std::to_string(i <= h.dim[0] ? h.dim[i] : 1));
  }
  for (int i = 1; i <= h.dim[0]; ++i) {
    if (h.dim[i] < 1) {
      fail(ErrorCategory::invalid_argument, path,
           "has dim[" + std::to_string(i) + "] = " + std::to_string(h.dim[i]) +
               "; every extent up to dim[0] = " + std::to_string(h.dim[0]) + " must be >= 1");
    }
  }
  for (int i = 6; i <= h.dim[0]; ++i) {
    if (h.dim[i] > 1) {
      fail(ErrorCategory::unsupported, path,
           "has " + std::to_string(h.dim[0]) + " dimensions (" + dims_list +
               "); volren reads x, y, z, a time point of dim[4] (\"time\") and a component "
               "of dim[5] (\"channel\"); dims 6 and 7 must be 1");
    }
  }
  const int d = h.datatype;
  const bool supported = d == DT_UINT8 || d == DT_INT8 || d == DT_UINT16 || d == DT_INT16 ||
                         d == DT_UINT32 || d == DT_INT32 || d == DT_UINT64 || d == DT_INT64 ||
                         d == DT_FLOAT32 || d == DT_FLOAT64;
  if (!supported) {
    fail(ErrorCategory::unsupported, path,
         "has voxels of type " + type_name(d) + "; expected a real scalar type");
  }
  const double minimum = h.single_file ? static_cast<double>(h.header_bytes + 4) : 0.0;
  if (!std::isfinite(h.vox_offset) || h.vox_offset < minimum ||
      h.vox_offset != std::floor(h.vox_offset) || h.vox_offset > 9.0e18) {
    fail(ErrorCategory::invalid_argument, path,
         "has vox_offset = " + number_text(h.vox_offset) + "; must be a whole number of bytes" +
             (h.single_file ? " from " + number_text(minimum) + " (the end of the header)"
                            : std::string(" >= 0")));
  }
}

}  // namespace

bool have_nifti() noexcept { return true; }

LoadedVolume read_nifti(const fs::path& path, const VolumePick& pick) {
  std::lock_guard<std::mutex> lock(nifti_mutex());
  nifti_set_debug_level(0);
  io_detail::require_readable_file(path);
  check_siblings(path);
  const std::string name = path.string();
  std::unique_ptr<char, decltype(&std::free)> header_name(nifti_findhdrname(name.c_str()),
                                                          &std::free);
  if (!header_name) fail(ErrorCategory::io, path, "has no NIfTI header file");
  const RawHeader raw = read_raw_header(path, header_name.get());
  check_header(path, raw);
  if (pick.index) {
    throw Error(ErrorCategory::invalid_argument, "index",
                path.string() + ": NIfTI images are picked by \"time\" (dim[4]) and " +
                    "\"channel\" (dim[5]); \"index\" is for HDF5 datasets");
  }

  ImagePtr header(nifti_image_read(name.c_str(), 0));
  if (!header) {
    fail(ErrorCategory::io, path, "is not a NIfTI-1/NIfTI-2 file, or its header is damaged");
  }
  const nifti_image& h = *header;
  const auto extent = [&](int i) -> std::size_t {
    return i <= raw.dim[0] ? static_cast<std::size_t>(raw.dim[i]) : 1;
  };
  const Dims dims = io_detail::checked_dims(path, extent(1), extent(2), extent(3));
  const std::size_t times = extent(4), components = extent(5);
  const int datatype = raw.datatype;
  LoadedVolume out;
  out.stored_type = type_name(datatype);
  FileLayout& layout = out.layout;
  layout.kind = "NIfTI";
  const char* axis_names[] = {"", "x", "y", "z", "t", "c"};
  for (int i = 1; i <= std::min<std::int64_t>(raw.dim[0], 5); ++i) {
    layout.shape.push_back({axis_names[i], extent(i)});
  }
  layout.times = times;
  layout.channels = components;
  const std::size_t time = io_detail::picked_index(path, pick.time, times, "time",
                                                   "time points (dim[4])", pick.first_when_unset);
  const std::size_t component = io_detail::picked_index(
      path, pick.channel, components, "channel", "components (dim[5])", pick.first_when_unset);
  if (times > 1 || pick.time) layout.picked.time = time;
  if (components > 1 || pick.channel) layout.picked.channel = component;
  // Every voxel of every time point and component: the whole image must be in the file.
  const io_detail::Claim claim = io_detail::claim_of(
      path,
      io_detail::dims_text(dims) +
          (times * components > 1 ? "x" + std::to_string(times) + "x" + std::to_string(components)
                                  : std::string()) +
          " " + out.stored_type,
      dims.count() * times * components, static_cast<std::uint64_t>(h.nbyper));
  if (static_cast<std::uint64_t>(h.nvox) != dims.count() * times * components ||
      h.datatype != datatype) {
    fail(ErrorCategory::io, path,
         "header is inconsistent: nvox = " + std::to_string(h.nvox) + " but the dims hold " +
             std::to_string(dims.count() * times * components));
  }

  // The data file must hold what the header claims, before libnifti2 allocates it.
  const std::string data_file = h.iname != nullptr ? h.iname : name;
  io_detail::require_data_file(path, data_file, "voxel data file");
  const auto offset = static_cast<std::uint64_t>(raw.vox_offset);
  std::error_code ec;
  const std::uint64_t file_bytes = fs::file_size(data_file, ec);
  if (ec) fail(ErrorCategory::io, path, "cannot get the size of " + data_file);
  const std::string in = data_file == name ? "" : " in " + data_file;
  if (is_gzipped(data_file)) {
    const std::uint64_t ratio = io_detail::kMaxDeflateRatio;
    io_detail::check_claim(
        path, {claim.what, claim.bytes + offset}, io_detail::times_ratio(file_bytes, ratio),
        io_detail::compressed_holds(file_bytes, "gzip", ratio) + in + " (counting the " +
            std::to_string(offset) + " bytes before the voxels)");
  } else {
    const std::uint64_t after = file_bytes > offset ? file_bytes - offset : 0;
    io_detail::check_claim(path, claim, after,
                           "holds " + std::to_string(after) + " bytes after its vox_offset of " +
                               std::to_string(offset) + " (" +
                               (in.empty() ? "the file" : data_file) + " has " +
                               std::to_string(file_bytes) + " bytes)");
  }

  // libnifti2's buffer and the volume's are both held while the samples are copied or converted.
  HostMemoryReservation library_buffer(dims.count() * times * components,
                                       static_cast<std::size_t>(h.nbyper), path.string());
  const double slope_raw = h.scl_slope, inter_raw = h.scl_inter;
  // NIfTI's value = scl_slope * stored + scl_inter, where scl_slope != 0.
  const bool scaled = slope_raw != 0.0 && std::isfinite(slope_raw) && std::isfinite(inter_raw) &&
                      (slope_raw != 1.0 || inter_raw != 0.0);
  const std::size_t count = dims.count();
  const bool keep_u8 = !scaled && datatype == DT_UINT8;
  const bool keep_u16 = !scaled && datatype == DT_UINT16;
  io_detail::Samples<std::uint8_t> u8;
  io_detail::Samples<std::uint16_t> u16;
  io_detail::Samples<float> f32;
  if (keep_u8) {
    u8 = io_detail::allocate_samples<std::uint8_t>(path, count);
  } else if (keep_u16) {
    u16 = io_detail::allocate_samples<std::uint16_t>(path, count);
  } else {
    f32 = io_detail::allocate_samples<float>(path, count);
  }
  {
    // libnifti2 reads the whole image (its collapsed-image reader prints on short reads
    // whatever the debug level); the block of the time point and component picked is copied.
    ImagePtr image(nifti_image_read(name.c_str(), 1));
    if (!image || image->data == nullptr) fail_data(path, h);
    const std::size_t block = component * times + time;  // dim[5] varies slower than dim[4]
    const void* data = static_cast<const unsigned char*>(image->data) +
                       block * count * static_cast<std::size_t>(h.nbyper);
    if (keep_u8) {
      std::memcpy(u8.begin(), data, count);
    } else if (keep_u16) {
      std::memcpy(u16.begin(), data, count * 2);
    } else {
      convert(datatype, data, count, scaled ? slope_raw : 1.0, scaled ? inter_raw : 0.0,
              f32.begin());
    }
  }
  library_buffer.release();
  if (keep_u8) {
    out.volume = u8.to_volume(dims);
  } else if (keep_u16) {
    out.volume = u16.to_volume(dims);
  } else {
    out.volume = f32.to_volume(dims);
    if (scaled) {
      std::ostringstream s;
      s << path.string() << ": applied scl_slope " << slope_raw << " and scl_inter " << inter_raw
        << " to its " << out.stored_type << " voxels; the volume is float32";
      out.warnings.push_back(s.str());
    } else if (datatype != DT_FLOAT32) {
      out.warnings.push_back(io_detail::conversion_warning(path, "the image", out.stored_type));
    }
  }

  // |pixdim[1..3]| as the header has them; micrometres where xyzt_units names a length unit.
  double scale = 1.0;
  const int units = XYZT_TO_SPACE(raw.xyzt_units);
  if (units == NIFTI_UNITS_METER) scale = 1e6;
  if (units == NIFTI_UNITS_MM) scale = 1e3;
  const auto pixdim = [&](int i) {
    return i <= raw.dim[0] ? std::abs(raw.pixdim[i]) * scale : scale;
  };
  const std::size_t warnings_before = out.warnings.size();
  out.spacing = io_detail::usable_spacing(path, "pixdim[1..3]", pixdim(1), pixdim(2), pixdim(3),
                                          out.warnings);
  out.spacing_from_file = out.warnings.size() == warnings_before;
  out.spacing_origin = "pixdim";
  if (out.spacing_from_file) {
    out.spacing_source = {SpacingSource::file, SpacingSource::file, SpacingSource::file};
    const auto raw_pixdim = [&](int i) {
      return static_cast<float>(i <= raw.dim[0] ? std::abs(raw.pixdim[i]) : 1.0);
    };
    out.file_spacing = {raw_pixdim(1), raw_pixdim(2), raw_pixdim(3)};
    out.file_unit = units == NIFTI_UNITS_METER    ? "m"
                    : units == NIFTI_UNITS_MM     ? "mm"
                    : units == NIFTI_UNITS_MICRON ? "um"
                                                  : "";
  }
  // The orientation is reported, not applied: volren draws every format in index order.
  const auto orientation = [&](const char* form, int code, const nifti_dmat44& m) {
    if (code <= 0) return;
    int i = 0, j = 0, k = 0;
    nifti_dmat44_to_orientation(m, &i, &j, &k);
    out.notes.push_back(std::string(form) + " (" + nifti_xform_string(code) + "): i " +
                        nifti_orientation_string(i) + ", j " + nifti_orientation_string(j) +
                        ", k " + nifti_orientation_string(k) +
                        "; not applied (volren draws the volume in index order)");
  };
  orientation("qform", h.qform_code, h.qto_xyz);
  orientation("sform", h.sform_code, h.sto_xyz);
  return out;
}

}  // namespace volren

#else  // !VOLREN_HAVE_NIFTI

namespace volren {

bool have_nifti() noexcept { return false; }

LoadedVolume read_nifti(const std::filesystem::path& path, const VolumePick&) {
  io_detail::throw_format_unavailable(path, "NIfTI", "libnifti2-dev");
}

}  // namespace volren

#endif
