// NIfTI-1 and NIfTI-2 volumes through libnifti2 (nifti_clib): .nii, .nii.gz and .hdr/.img
// pairs, either byte order (the library swaps to native while reading).
//
// libnifti2 prints its diagnostics to stderr unless its global debug level is 0, which this
// reader sets; it then gives no reasons, so the reader diagnoses failures itself (header
// readable? voxel data as long as the header says?). One mutex serializes volren's calls.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/limits.hpp"

#if VOLREN_HAVE_NIFTI

#include <nifti2_io.h>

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

// Why nifti_image_read(path, 1) failed when the header alone reads fine.
[[noreturn]] void fail_data(const fs::path& path, const nifti_image& header) {
  const std::uint64_t need =
      static_cast<std::uint64_t>(header.nvox) * static_cast<std::uint64_t>(header.nbyper);
  const std::string data_file = header.iname != nullptr ? header.iname : path.string();
  std::error_code ec;
  if (!fs::exists(data_file, ec)) {
    fail(ErrorCategory::io, path, "its voxel data file " + data_file + " does not exist");
  }
  if (!is_gzipped(data_file)) {
    const std::uintmax_t size = fs::file_size(data_file, ec);
    const std::uint64_t offset = header.iname_offset > 0 ? header.iname_offset : 0;
    if (!ec && size < offset + need) {
      fail(ErrorCategory::io, path,
           "is truncated: the header says " + std::to_string(need) +
               " bytes of voxel data from "
               "offset " +
               std::to_string(offset) + ", but " + data_file + " has " + std::to_string(size) +
               " bytes");
    }
  }
  fail(ErrorCategory::io, path,
       "cannot read its " + std::to_string(need) + " bytes of voxel data (truncated or corrupt)");
}

}  // namespace

bool have_nifti() noexcept { return true; }

LoadedVolume read_nifti(const fs::path& path) {
  std::lock_guard<std::mutex> lock(nifti_mutex());
  nifti_set_debug_level(0);
  io_detail::require_readable_file(path);
  const std::string name = path.string();

  // Header first: it tells "not NIfTI" apart from "damaged data".
  ImagePtr header(nifti_image_read(name.c_str(), 0));
  if (!header) {
    fail(ErrorCategory::io, path, "is not a NIfTI-1/NIfTI-2 file, or its header is damaged");
  }
  const nifti_image& h = *header;
  std::string dims_list;
  for (int i = 1; i <= 7; ++i) {
    io_detail::append_item(dims_list, " ", std::to_string(i <= h.dim[0] ? h.dim[i] : 1));
  }
  for (int i = 4; i <= h.dim[0] && i <= 7; ++i) {
    if (h.dim[i] > 1) {
      fail(ErrorCategory::unsupported, path,
           "has " + std::to_string(h.dim[0]) + " dimensions (" + dims_list +
               "); only 3-D volumes (dims 4 to 7 of size 1) are supported");
    }
  }
  for (int i = 1; i <= h.dim[0] && i <= 3; ++i) {
    if (h.dim[i] < 1) {
      fail(ErrorCategory::invalid_argument, path,
           "has dim[" + std::to_string(i) + "] = " + std::to_string(h.dim[i]) + "; must be >= 1");
    }
  }
  const auto extent = [&](int i) -> std::size_t {
    return i <= h.dim[0] ? static_cast<std::size_t>(h.dim[i]) : 1;
  };
  const Dims dims = io_detail::checked_dims(path, extent(1), extent(2), extent(3));
  const int datatype = h.datatype;
  LoadedVolume out;
  out.stored_type = type_name(datatype);
  const bool supported = datatype == DT_UINT8 || datatype == DT_INT8 || datatype == DT_UINT16 ||
                         datatype == DT_INT16 || datatype == DT_UINT32 || datatype == DT_INT32 ||
                         datatype == DT_UINT64 || datatype == DT_INT64 || datatype == DT_FLOAT32 ||
                         datatype == DT_FLOAT64;
  if (!supported) {
    fail(ErrorCategory::unsupported, path,
         "has voxels of type " + out.stored_type + "; expected a real scalar type");
  }
  if (static_cast<std::uint64_t>(h.nvox) != dims.count()) {
    fail(ErrorCategory::io, path,
         "header is inconsistent: nvox = " + std::to_string(h.nvox) + " but the dims hold " +
             std::to_string(dims.count()));
  }

  // libnifti allocates nvox * nbyper for the data before reading it: check that against the
  // host-memory limit first (found by fuzz_nifti: a 357-byte file asked for 10 GB).
  check_host_allocation(dims.count(), static_cast<std::size_t>(h.nbyper > 0 ? h.nbyper : 1),
                        path.string());
  ImagePtr image(nifti_image_read(name.c_str(), 1));
  if (!image || image->data == nullptr) fail_data(path, h);
  const nifti_image& im = *image;

  // NIfTI's value = scl_slope * stored + scl_inter, where scl_slope != 0.
  const bool scaled = im.scl_slope != 0.0 && std::isfinite(im.scl_slope) &&
                      std::isfinite(im.scl_inter) && (im.scl_slope != 1.0 || im.scl_inter != 0.0);
  const std::size_t count = dims.count();
  if (!scaled && datatype == DT_UINT8) {
    auto data = io_detail::allocate_samples<std::uint8_t>(path, count);
    std::memcpy(data.data(), im.data, count);
    out.volume = Volume::from_vector<std::uint8_t>(dims, std::move(data));
  } else if (!scaled && datatype == DT_UINT16) {
    auto data = io_detail::allocate_samples<std::uint16_t>(path, count);
    std::memcpy(data.data(), im.data, count * 2);
    out.volume = Volume::from_vector<std::uint16_t>(dims, std::move(data));
  } else {
    auto data = io_detail::allocate_samples<float>(path, count);
    const double slope = scaled ? im.scl_slope : 1.0;
    const double inter = scaled ? im.scl_inter : 0.0;
    convert(datatype, im.data, count, slope, inter, data.data());
    out.volume = Volume::from_vector<float>(dims, std::move(data));
    if (scaled) {
      std::ostringstream s;
      s << path.string() << ": applied scl_slope " << im.scl_slope << " and scl_inter "
        << im.scl_inter << " to its " << out.stored_type << " voxels; the volume is float32";
      out.warnings.push_back(s.str());
    } else if (datatype != DT_FLOAT32) {
      out.warnings.push_back(io_detail::conversion_warning(path, "the image", out.stored_type));
    }
  }

  // pixdim[1..3]; micrometres where xyzt_units names a length unit.
  double scale = 1.0;
  if (im.xyz_units == NIFTI_UNITS_METER) scale = 1e6;
  if (im.xyz_units == NIFTI_UNITS_MM) scale = 1e3;
  const auto pixdim = [&](int i) {
    return i <= im.dim[0] ? std::abs(im.pixdim[i]) * scale : scale;
  };
  const std::size_t warnings_before = out.warnings.size();
  out.spacing = io_detail::usable_spacing(path, "pixdim[1..3]", pixdim(1), pixdim(2), pixdim(3),
                                          out.warnings);
  out.spacing_from_file = out.warnings.size() == warnings_before;
  return out;
}

}  // namespace volren

#else  // !VOLREN_HAVE_NIFTI

namespace volren {

bool have_nifti() noexcept { return false; }

LoadedVolume read_nifti(const std::filesystem::path& path) {
  io_detail::throw_format_unavailable(path, "NIfTI", "libnifti2-dev");
}

}  // namespace volren

#endif
