// NRRD volumes through teem's nrrd library (libteem-dev): attached (.nrrd) and detached
// (.nhdr + data file) headers, every encoding teem supports (raw, gzip, bzip2, ascii, hex),
// either byte order; teem converts to native byte order while reading.
//
// teem keeps error messages in its global "biff" store, which is not thread-safe; one mutex
// serializes volren's teem calls.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/limits.hpp"

#if VOLREN_HAVE_NRRD

#include <teem/nrrd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace volren {

namespace fs = std::filesystem;

namespace {

std::mutex& teem_mutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(ErrorCategory category, const fs::path& file, const std::string& what) {
  throw Error(category, file.string(), what);
}

// teem's accumulated messages for the nrrd library, one line per call level, joined.
std::string teem_reason() {
  char* raw = biffGetDone(NRRD);
  if (raw == nullptr) return "teem gave no reason";
  std::string text(raw);
  std::free(raw);
  std::string out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (line.rfind("[nrrd] ", 0) == 0) line = line.substr(7);
    if (!line.empty()) io_detail::append_item(out, "; ", line);
    start = end + 1;
  }
  return out.empty() ? "teem gave no reason" : out;
}

struct NrrdNuker {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct NrrdNixer {
  void operator()(Nrrd* n) const { nrrdNix(n); }
};
struct IoStateNixer {
  void operator()(NrrdIoState* n) const { nrrdIoStateNix(n); }
};

std::string type_name(int type) {
  switch (type) {
    case nrrdTypeChar:
      return "int8";
    case nrrdTypeUChar:
      return "uint8";
    case nrrdTypeShort:
      return "int16";
    case nrrdTypeUShort:
      return "uint16";
    case nrrdTypeInt:
      return "int32";
    case nrrdTypeUInt:
      return "uint32";
    case nrrdTypeLLong:
      return "int64";
    case nrrdTypeULLong:
      return "uint64";
    case nrrdTypeFloat:
      return "float32";
    case nrrdTypeDouble:
      return "float64";
    case nrrdTypeBlock:
      return "block";
    default:
      return "unknown";
  }
}

template <class T>
void to_float(const void* in, std::size_t count, float* out) {
  const T* p = static_cast<const T*>(in);
  for (std::size_t i = 0; i < count; ++i) out[i] = static_cast<float>(p[i]);
}

// Micrometres per unit for the units NRRD files commonly state; 0 when not recognized.
double micrometres_per(const char* unit) {
  if (unit == nullptr) return 0.0;
  const std::string u(unit);
  if (u == "um" || u == "micron" || u == "microns" || u == "\xC2\xB5m" || u == "micrometer" ||
      u == "micrometre") {
    return 1.0;
  }
  if (u == "nm") return 1e-3;
  if (u == "mm") return 1e3;
  if (u == "cm") return 1e4;
  if (u == "m") return 1e6;
  return 0.0;
}

}  // namespace

bool have_nrrd() noexcept { return true; }

LoadedVolume read_nrrd(const fs::path& path) {
  std::lock_guard<std::mutex> lock(teem_mutex());
  io_detail::require_readable_file(path);
  // nrrdLoad also reads PNG, PNM, VTK and plain text; only NRRD is meant here, and teem's
  // text reader leaks per call (found by fuzz_nrrd).
  {
    char magic[7] = {};
    std::FILE* f = std::fopen(path.string().c_str(), "rb");
    const bool is_nrrd = f != nullptr && std::fread(magic, 1, sizeof magic, f) == sizeof magic &&
                         std::memcmp(magic, "NRRD000", sizeof magic) == 0;
    if (f != nullptr) std::fclose(f);
    if (!is_nrrd) fail(ErrorCategory::io, path, "is not a NRRD file (no NRRD000x magic)");
  }
  std::unique_ptr<Nrrd, NrrdNuker> nrrd(nrrdNew());
  if (!nrrd) fail(ErrorCategory::out_of_host_memory, path, "cannot allocate a teem nrrd");
  // The header first: teem allocates what the header claims, so the size is checked against
  // the host-memory limit before the data is read (volren/limits.hpp).
  {
    std::unique_ptr<NrrdIoState, NrrdIoState* (*)(NrrdIoState*)> nio(nrrdIoStateNew(),
                                                                       nrrdIoStateNix);
    if (!nio) fail(ErrorCategory::out_of_host_memory, path, "cannot allocate a teem state");
    nio->skipData = AIR_TRUE;
    if (nrrdLoad(nrrd.get(), path.string().c_str(), nio.get()) != 0) {
      fail(ErrorCategory::io, path, "cannot read as NRRD (" + teem_reason() + ")");
    }
    std::size_t count = 1;
    for (unsigned int a = 0; a < nrrd->dim && a < NRRD_DIM_MAX; ++a) {
      const std::size_t size = nrrd->axis[a].size;
      if (size != 0 && count > SIZE_MAX / size) {
        fail(ErrorCategory::io, path, "header sizes overflow the voxel count");
      }
      count *= size;
    }
    check_host_allocation(count, nrrdElementSize(nrrd.get()), path.string());
    nrrdEmpty(nrrd.get());
  }
  if (nrrdLoad(nrrd.get(), path.string().c_str(), nullptr) != 0) {
    fail(ErrorCategory::io, path, "cannot read as NRRD (" + teem_reason() + ")");
  }
  const Nrrd& n = *nrrd;
  const unsigned int dim = n.dim;
  if (dim < 1 || dim > NRRD_DIM_MAX) fail(ErrorCategory::io, path, "has no axes");
  // Axes 0, 1, 2 are x, y, z (axis 0 fastest); further axes are allowed only with size 1.
  std::string sizes;
  for (unsigned int a = 0; a < dim; ++a) {
    io_detail::append_item(sizes, " ", std::to_string(n.axis[a].size));
  }
  for (unsigned int a = 3; a < dim; ++a) {
    if (n.axis[a].size != 1) {
      fail(ErrorCategory::unsupported, path,
           "has " + std::to_string(dim) + " axes of sizes " + sizes +
               "; expected at most 3 (x, y, z)");
    }
  }
  const auto size = [&](unsigned int a) -> std::size_t { return a < dim ? n.axis[a].size : 1; };
  const Dims dims = io_detail::checked_dims(path, size(0), size(1), size(2));

  LoadedVolume out;
  out.stored_type = type_name(n.type);
  const std::size_t count = dims.count();
  if (n.data == nullptr) fail(ErrorCategory::io, path, "has no data");
  switch (n.type) {
    case nrrdTypeUChar: {
      auto data = io_detail::allocate_samples<std::uint8_t>(path, count);
      std::memcpy(data.data(), n.data, count);
      out.volume = Volume::from_vector<std::uint8_t>(dims, std::move(data));
      break;
    }
    case nrrdTypeUShort: {
      auto data = io_detail::allocate_samples<std::uint16_t>(path, count);
      std::memcpy(data.data(), n.data, count * 2);
      out.volume = Volume::from_vector<std::uint16_t>(dims, std::move(data));
      break;
    }
    case nrrdTypeFloat: {
      auto data = io_detail::allocate_samples<float>(path, count);
      std::memcpy(data.data(), n.data, count * 4);
      out.volume = Volume::from_vector<float>(dims, std::move(data));
      break;
    }
    case nrrdTypeChar:
    case nrrdTypeShort:
    case nrrdTypeInt:
    case nrrdTypeUInt:
    case nrrdTypeLLong:
    case nrrdTypeULLong:
    case nrrdTypeDouble: {
      auto data = io_detail::allocate_samples<float>(path, count);
      switch (n.type) {
        case nrrdTypeChar:
          to_float<std::int8_t>(n.data, count, data.data());
          break;
        case nrrdTypeShort:
          to_float<std::int16_t>(n.data, count, data.data());
          break;
        case nrrdTypeInt:
          to_float<std::int32_t>(n.data, count, data.data());
          break;
        case nrrdTypeUInt:
          to_float<std::uint32_t>(n.data, count, data.data());
          break;
        case nrrdTypeLLong:
          to_float<std::int64_t>(n.data, count, data.data());
          break;
        case nrrdTypeULLong:
          to_float<std::uint64_t>(n.data, count, data.data());
          break;
        default:
          to_float<double>(n.data, count, data.data());
          break;
      }
      out.volume = Volume::from_vector<float>(dims, std::move(data));
      out.warnings.push_back(io_detail::conversion_warning(path, "the data", out.stored_type));
      break;
    }
    default:
      fail(ErrorCategory::unsupported, path,
           "has samples of type " + out.stored_type + "; expected numbers");
  }

  // Spacing per axis: "spacings", or the length of "space directions".
  double spacing[3] = {1.0, 1.0, 1.0};
  double scale[3] = {0.0, 0.0, 0.0};
  bool any = false;
  for (unsigned int a = 0; a < dim && a < 3; ++a) {
    double s = 0.0;
    double direction[NRRD_SPACE_DIM_MAX];
    const int status = nrrdSpacingCalculate(&n, a, &s, direction);
    if (status == nrrdSpacingStatusScalarNoSpace || status == nrrdSpacingStatusScalarWithSpace ||
        status == nrrdSpacingStatusDirection) {
      spacing[a] = std::abs(s);  // a negative spacing only flips the axis
      any = true;
      scale[a] =
          micrometres_per(status == nrrdSpacingStatusDirection && a < n.spaceDim ? n.spaceUnits[a]
                                                                                 : n.axis[a].units);
    }
  }
  if (any) {
    // Convert to µm only when every spaced axis states a known unit, so the ratios stay right.
    bool all_known = true;
    for (unsigned int a = 0; a < dim && a < 3; ++a) all_known = all_known && scale[a] > 0.0;
    if (all_known) {
      for (unsigned int a = 0; a < dim && a < 3; ++a) spacing[a] *= scale[a];
    }
    out.spacing_from_file = true;
  }
  out.spacing = io_detail::usable_spacing(path, "axis spacings (x, y, z)", spacing[0], spacing[1],
                                          spacing[2], out.warnings);
  return out;
}

void write_nrrd(const fs::path& path, const Volume& volume, const Vec3* spacing_xyz, bool gzip) {
  std::lock_guard<std::mutex> lock(teem_mutex());
  const std::string ext = path.extension().string();
  if (ext == ".nhdr") {
    fail(ErrorCategory::unsupported, path,
         "write_nrrd writes attached headers; name the file .nrrd, not .nhdr");
  }
  if (spacing_xyz != nullptr) {
    for (float v : {spacing_xyz->x, spacing_xyz->y, spacing_xyz->z}) {
      if (!(std::isfinite(v) && v > 0.0f)) {
        fail(ErrorCategory::invalid_argument, path, "spacing must be finite and > 0 on every axis");
      }
    }
  }
  if (gzip && !nrrdEncodingGzip->available()) {
    fail(ErrorCategory::unsupported, path, "this teem has no gzip encoding");
  }
  int type = nrrdTypeFloat;
  if (volume.type() == SampleType::uint16) type = nrrdTypeUShort;
  if (volume.type() == SampleType::uint8) type = nrrdTypeUChar;
  const Dims d = volume.dims();

  io_detail::TemporaryOutput out(path);
  std::unique_ptr<Nrrd, NrrdNixer> nrrd(nrrdNew());
  std::unique_ptr<NrrdIoState, IoStateNixer> nio(nrrdIoStateNew());
  if (!nrrd || !nio) fail(ErrorCategory::out_of_host_memory, path, "cannot allocate a teem nrrd");
  // teem only reads the data while saving; nrrdNix (not nrrdNuke) leaves it alone.
  if (nrrdWrap_va(nrrd.get(), const_cast<void*>(volume.data()), type, 3u, d.x, d.y, d.z) != 0) {
    fail(ErrorCategory::invalid_argument, path,
         "cannot describe the volume (" + teem_reason() + ")");
  }
  if (spacing_xyz != nullptr) {
    nrrdAxisInfoSet_va(nrrd.get(), nrrdAxisInfoSpacing, static_cast<double>(spacing_xyz->x),
                       static_cast<double>(spacing_xyz->y), static_cast<double>(spacing_xyz->z));
  }
  nio->format = nrrdFormatNRRD;  // whatever the extension says
  nio->encoding = gzip ? nrrdEncodingGzip : nrrdEncodingRaw;
  nio->detachedHeader = AIR_FALSE;
  if (nrrdSave(out.temporary().string().c_str(), nrrd.get(), nio.get()) != 0) {
    fail(ErrorCategory::io, path, "write failed (" + teem_reason() + ")");
  }
  out.commit();
}

}  // namespace volren

#else  // !VOLREN_HAVE_NRRD

namespace volren {

bool have_nrrd() noexcept { return false; }

LoadedVolume read_nrrd(const std::filesystem::path& path) {
  io_detail::throw_format_unavailable(path, "NRRD", "libteem-dev");
}
void write_nrrd(const std::filesystem::path& path, const Volume&, const Vec3*, bool) {
  io_detail::throw_format_unavailable(path, "NRRD", "libteem-dev");
}

}  // namespace volren

#endif
