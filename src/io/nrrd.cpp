// NRRD volumes through teem's nrrd library (libteem-dev): attached (.nrrd) and detached
// (.nhdr + data files) headers, raw, gzip, bzip2, ascii and hex encodings, either byte order;
// teem converts to native byte order while reading.
//
// teem allocates the data the header claims before it reads any of it, and opens every data
// file a detached header names (even when asked for the header only). So the header is read
// first with teem's own parser and every data file it names is checked while teem parses the
// "data file" field, before teem opens it (TeemCall below); then the claimed size is compared
// with what the data files can hold (volume_sources.hpp), and only then is the data read.
//
// teem keeps error messages in its global "biff" store and its print switch
// (nrrdStateVerboseIO) is global, so one mutex serializes volren's teem calls.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/limits.hpp"

#if VOLREN_HAVE_NRRD

#include <teem/nrrd.h>

#if VOLREN_HAVE_BZIP2
#include <bzlib.h>
#endif

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <system_error>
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

// ---- data files ----------------------------------------------------------------------------

using ParseField = int (*)(FILE*, Nrrd*, NrrdIoState*, int);

// What the wrapped "data file" parser learned, for the header being read.
struct DataFiles {
  fs::path header;
  std::vector<fs::path> files;   // empty: the data is attached to the header
  std::optional<Error> refused;  // thrown once teem returns
};

DataFiles* g_data_files = nullptr;       // guarded by teem_mutex()
ParseField g_parse_data_file = nullptr;  // teem's own parser, while wrapped

// Checks a "data file: fmt.%03d min max step" template: exactly one integer conversion, since
// teem passes it to sprintf with one int.
bool is_number_template(const std::string& format) {
  int conversions = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') continue;
    std::size_t j = i + 1;
    while (j < format.size() && format[j] >= '0' && format[j] <= '9') ++j;
    if (j >= format.size() || format[j] != 'd') return false;
    ++conversions;
    i = j;
  }
  return conversions == 1;
}

// The file names teem opens for the header's data, by nrrdIoStateDataFileIterNext's rules:
// names not starting with '/' (or a drive letter) are relative to the header's directory.
std::vector<fs::path> data_file_names(NrrdIoState& nio, const fs::path& header) {
  const auto full = [&](const std::string& name) -> fs::path {
    if (name == "-") {
      fail(ErrorCategory::io, header,
           "names standard input (\"data file: -\") as its data file; only files are read");
    }
    const bool relative = name.empty() || (name[0] != '/' && (name.size() < 2 || name[1] != ':'));
    return relative ? fs::path(nio.path != nullptr ? nio.path : ".") / name : fs::path(name);
  };
  std::vector<fs::path> files;
  if (nio.dataFNFormat != nullptr) {
    const std::string format = nio.dataFNFormat;
    if (!is_number_template(format)) {
      fail(ErrorCategory::io, header,
           "data file template \"" + format + "\" must hold exactly one %d");
    }
    const unsigned int count = _nrrdDataFNNumber(&nio);
    std::vector<char> name(format.size() + 32);
    long long index = nio.dataFNMin;
    for (unsigned int i = 0; i < count; ++i, index += nio.dataFNStep) {
      std::snprintf(name.data(), name.size(), format.c_str(), static_cast<int>(index));
      files.push_back(full(name.data()));
    }
  } else {
    for (unsigned int i = 0; i < nio.dataFNArr->len; ++i) files.push_back(full(nio.dataFN[i]));
  }
  return files;
}

// Stands in for teem's "data file" field parser while volren reads: teem's parser fills in the
// names, then each is checked before teem can open it. A refusal fails the header parse.
int checked_parse_data_file(FILE* file, Nrrd* nrrd, NrrdIoState* nio, int use_biff) {
  const int status = g_parse_data_file(file, nrrd, nio, use_biff);
  if (status != 0 || g_data_files == nullptr) return status;
  try {
    g_data_files->files = data_file_names(*nio, g_data_files->header);
    const std::size_t n = g_data_files->files.size();
    for (std::size_t i = 0; i < n; ++i) {
      io_detail::require_data_file(
          g_data_files->header, g_data_files->files[i],
          n == 1 ? std::string("data file")
                 : "data file " + std::to_string(i + 1) + " of " + std::to_string(n) + ",");
    }
    return 0;
  } catch (const Error& e) {
    g_data_files->refused = e;
  } catch (...) {  // nothing may unwind through teem's C frames
    g_data_files->refused = Error(ErrorCategory::out_of_host_memory, g_data_files->header.string(),
                                  "cannot check its data files");
  }
  if (use_biff) biffAddf(NRRD, "volren refused the data file");
  return 1;
}

// Holds teem for one volren call: the mutex, teem's print switch off (its warnings, e.g. for
// data after the end of raw data, went to stderr; volren reports them itself) and the data
// file check installed in teem's field-parser table. All three are restored on exit.
class TeemCall {
 public:
  TeemCall() : lock_(teem_mutex()), verbose_(nrrdStateVerboseIO) {
    nrrdStateVerboseIO = 0;
    g_parse_data_file = nrrdFieldInfoParse[nrrdField_data_file];
    nrrdFieldInfoParse[nrrdField_data_file] = checked_parse_data_file;
  }
  ~TeemCall() {
    nrrdFieldInfoParse[nrrdField_data_file] = g_parse_data_file;
    g_data_files = nullptr;
    nrrdStateVerboseIO = verbose_;
  }
  TeemCall(const TeemCall&) = delete;
  TeemCall& operator=(const TeemCall&) = delete;

  /// nrrdLoad with the data files of `header` checked into `files`; throws the refusal, or
  /// Error(io) with teem's reason when teem fails.
  void load(Nrrd* nrrd, const fs::path& header, NrrdIoState* nio, DataFiles& files) {
    files = DataFiles{header, {}, std::nullopt};
    g_data_files = &files;
    const int status = nrrdLoad(nrrd, header.string().c_str(), nio);
    g_data_files = nullptr;
    if (files.refused) {
      (void)teem_reason();  // clear biff
      throw *files.refused;
    }
    if (status != 0) fail(ErrorCategory::io, header, "cannot read as NRRD (" + teem_reason() + ")");
  }

 private:
  std::lock_guard<std::mutex> lock_;
  int verbose_;
};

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

// ---- what the data can hold ----------------------------------------------------------------

// Where one data file's data starts and how many bytes follow.
struct DataSource {
  fs::path file;
  std::uint64_t offset = 0;
  std::uint64_t bytes = 0;
};

std::uint64_t file_size(const fs::path& header, const fs::path& file) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (ec) fail(ErrorCategory::io, header, "cannot get the size of " + file.string());
  return size;
}

// Offset after the first `lines` lines of `file` (teem skips them before the data).
std::uint64_t after_lines(const fs::path& header, const fs::path& file, unsigned int lines) {
  std::FILE* f = std::fopen(file.string().c_str(), "rb");
  if (f == nullptr) fail(ErrorCategory::io, header, "cannot open " + file.string());
  std::uint64_t offset = 0;
  for (unsigned int seen = 0; seen < lines;) {
    const int c = std::fgetc(f);
    if (c == EOF) break;
    ++offset;
    if (c == '\n') ++seen;
  }
  std::fclose(f);
  return offset;
}

#if VOLREN_HAVE_BZIP2
// Decompresses the bzip2 stream at `source` without keeping the output, stopping once `want`
// bytes came out; returns how many did (fewer: the stream ended or is corrupt).
std::uint64_t bzip2_output(const fs::path& header, const DataSource& source, std::uint64_t want) {
  std::FILE* f = std::fopen(source.file.string().c_str(), "rb");
  if (f == nullptr) fail(ErrorCategory::io, header, "cannot open " + source.file.string());
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
  if (std::fseek(f, static_cast<long>(source.offset), SEEK_SET) != 0) return 0;
  bz_stream z{};
  if (BZ2_bzDecompressInit(&z, 0, 0) != BZ_OK) {
    fail(ErrorCategory::out_of_host_memory, header, "cannot start bzip2 decompression");
  }
  std::vector<char> in(1 << 16), out(1 << 16);
  std::uint64_t produced = 0;
  int status = BZ_OK;
  while (produced < want && status == BZ_OK) {
    if (z.avail_in == 0) {
      const std::size_t got = std::fread(in.data(), 1, in.size(), f);
      if (got == 0) break;
      z.next_in = in.data();
      z.avail_in = static_cast<unsigned int>(got);
    }
    z.next_out = out.data();
    z.avail_out = static_cast<unsigned int>(out.size());
    status = BZ2_bzDecompress(&z);
    produced += out.size() - z.avail_out;
  }
  BZ2_bzDecompressEnd(&z);
  return produced;
}
#endif

// The header's claim against its data: exact for raw, per value for text, the deflate bound
// for gzip, and for bzip2 (no useful bound: a run of one byte compresses ~1,000,000:1) the
// decompressed bytes counted when the claim exceeds that bound. Adds a warning for bytes
// after raw data (teem printed one).
void check_claim(const fs::path& path, const Nrrd& n, const NrrdIoState& nio,
                 const std::vector<DataSource>& sources, std::vector<std::string>& warnings) {
  std::string sizes;
  std::uint64_t count = 1;
  for (unsigned int a = 0; a < n.dim; ++a) {
    io_detail::append_item(sizes, "x", std::to_string(n.axis[a].size));
    const std::uint64_t size = n.axis[a].size;
    if (size != 0 && count > UINT64_MAX / size) {
      fail(ErrorCategory::io, path, "header sizes " + sizes + " overflow the voxel count");
    }
    count *= size;
  }
  const std::string what = sizes + " " + type_name(n.type);
  const io_detail::Claim all = io_detail::claim_of(path, what, count, nrrdElementSize(&n));
  // Each data file holds an equal share (teem reads count / files values from each).
  const std::uint64_t share = all.bytes / sources.size();
  const std::uint64_t skip = nio.byteSkip > 0 ? static_cast<std::uint64_t>(nio.byteSkip) : 0;
  const NrrdEncoding* encoding = nio.encoding;
  for (const DataSource& s : sources) {
    const bool attached = s.file == path;
    const io_detail::Claim claim{
        sources.size() == 1 ? what
                            : what + " (" + io_detail::size_text(share) + " from each of its " +
                                  std::to_string(sources.size()) + " data files)",
        share};
    const std::string where = attached ? " after its header" : " in " + s.file.string();
    if (encoding == nrrdEncodingRaw) {
      io_detail::check_claim(path, claim, s.bytes,
                             "holds " + std::to_string(s.bytes) + " bytes of data" + where);
      if (sources.size() == 1 && nio.byteSkip >= 0 && s.bytes > share) {
        warnings.push_back(path.string() + ": " + std::to_string(s.bytes - share) +
                           " bytes after its data" + where + " are ignored");
      }
    } else if (encoding == nrrdEncodingAscii) {
      // Each value takes a digit and the values are separated: at most (bytes + 1) / 2.
      const std::uint64_t values = (s.bytes + 1) / 2;
      io_detail::check_claim(path, claim, values * nrrdElementSize(&n),
                             "holds " + std::to_string(s.bytes) + " bytes of text" + where +
                                 ", room for at most " + std::to_string(values) + " values");
    } else if (encoding == nrrdEncodingHex) {
      io_detail::check_claim(path, claim, s.bytes / 2,
                             "holds " + std::to_string(s.bytes) + " hex digits" + where);
    } else if (encoding == nrrdEncodingGzip) {
      const io_detail::Claim with_skip{claim.what, claim.bytes + skip};
      io_detail::check_claim(
          path, with_skip, io_detail::times_ratio(s.bytes, io_detail::kMaxDeflateRatio),
          io_detail::compressed_holds(s.bytes, "gzip", io_detail::kMaxDeflateRatio) + where);
    } else if (encoding == nrrdEncodingBzip2) {
      const std::uint64_t want = claim.bytes + skip;
      if (want <= io_detail::times_ratio(s.bytes, io_detail::kMaxDeflateRatio)) continue;
#if VOLREN_HAVE_BZIP2
      const std::uint64_t got = bzip2_output(path, s, want);
      io_detail::check_claim(path, io_detail::Claim{claim.what, want}, got,
                             "its " + std::to_string(s.bytes) + " bytes of bzip2 data" + where +
                                 " decompress to " + std::to_string(got) + " bytes");
#else
      fail(ErrorCategory::unsupported, path,
           "claims " + claim.what + " from " + std::to_string(s.bytes) + " bytes of bzip2 data" +
               where + "; this volren was built without libbz2 to check that (install libbz2-dev)");
#endif
    } else {
      fail(ErrorCategory::unsupported, path,
           std::string("uses the ") + encoding->name +
               " encoding; volren reads raw, gzip, bzip2, ascii and hex NRRD data");
    }
  }
}

// The header of `path` (teem's parse, data files checked, data not read) and where its data
// lies. `nrrd` keeps the header's fields.
std::vector<DataSource> read_header(TeemCall& teem, Nrrd* nrrd, const fs::path& path,
                                    std::unique_ptr<NrrdIoState, IoStateNixer>& nio) {
  nio.reset(nrrdIoStateNew());
  if (!nio) fail(ErrorCategory::out_of_host_memory, path, "cannot allocate a teem state");
  nio->skipData = AIR_TRUE;
  // With one data file teem leaves it open, positioned where the data starts.
  nio->keepNrrdDataFileOpen = AIR_TRUE;
  DataFiles files;
  try {
    teem.load(nrrd, path, nio.get(), files);
  } catch (...) {
    // teem closed the header file; a detached data file it kept open is left to us.
    if (nio->dataFile != nullptr && nio->dataFile != nio->headerFile) std::fclose(nio->dataFile);
    nio->dataFile = nullptr;
    throw;
  }
  std::vector<DataSource> sources;
  if (nio->dataFile != nullptr) {
    // One data file (or the header itself), positioned after the skipped lines and bytes.
    const long at = std::ftell(nio->dataFile);
    std::fclose(nio->dataFile);
    nio->dataFile = nullptr;
    const fs::path file = files.files.empty() ? path : files.files.front();
    const std::uint64_t size = file_size(path, file);
    const std::uint64_t offset = at > 0 ? static_cast<std::uint64_t>(at) : 0;
    sources.push_back({file, offset, size > offset ? size - offset : 0});
    return sources;
  }
  // Several data files: each starts after its skipped lines and bytes.
  for (const fs::path& f : files.files) {
    std::uint64_t offset = after_lines(path, f, nio->lineSkip);
    if (!nio->encoding->isCompression && nio->byteSkip > 0) {
      offset += static_cast<std::uint64_t>(nio->byteSkip);
    }
    const std::uint64_t size = file_size(path, f);
    sources.push_back({f, offset, size > offset ? size - offset : 0});
  }
  if (sources.empty()) {
    fail(ErrorCategory::io, path, "names no data file and holds no data after its header");
  }
  return sources;
}

}  // namespace

bool have_nrrd() noexcept { return true; }

LoadedVolume read_nrrd(const fs::path& given) {
  TeemCall teem;
  io_detail::require_readable_file(given);
  const fs::path path = given == "-" ? fs::path(".") / given : given;  // teem reads "-" as stdin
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

  // The header first: shape and type are checked, and the claimed size against the data files
  // and the host-memory limit, before teem allocates and reads (volren/limits.hpp).
  LoadedVolume out;
  std::unique_ptr<NrrdIoState, IoStateNixer> nio;
  const std::vector<DataSource> sources = read_header(teem, nrrd.get(), path, nio);
  const unsigned int dim = nrrd->dim;
  if (dim < 1 || dim > NRRD_DIM_MAX) fail(ErrorCategory::io, path, "has no axes");
  // Axes 0, 1, 2 are x, y, z (axis 0 fastest); further axes are allowed only with size 1.
  std::string sizes;
  for (unsigned int a = 0; a < dim; ++a) {
    io_detail::append_item(sizes, " ", std::to_string(nrrd->axis[a].size));
  }
  for (unsigned int a = 3; a < dim; ++a) {
    if (nrrd->axis[a].size != 1) {
      fail(ErrorCategory::unsupported, path,
           "has " + std::to_string(dim) + " axes of sizes " + sizes +
               "; expected at most 3 (x, y, z)");
    }
  }
  const auto size = [&](unsigned int a) -> std::size_t { return a < dim ? nrrd->axis[a].size : 1; };
  const Dims dims = io_detail::checked_dims(path, size(0), size(1), size(2));
  const int type = nrrd->type;
  out.stored_type = type_name(type);
  const bool numeric = type >= nrrdTypeChar && type <= nrrdTypeDouble;
  if (!numeric) {
    fail(ErrorCategory::unsupported, path,
         "has samples of type " + out.stored_type + "; expected numbers");
  }
  check_claim(path, *nrrd, *nio, sources, out.warnings);
  const std::size_t count = dims.count();
  const std::size_t element = nrrdElementSize(nrrd.get());
  nio.reset();
  nrrdEmpty(nrrd.get());

  // teem's buffer and the volume's are both held while the samples are copied or converted.
  HostMemoryReservation teem_buffer(count, element, path.string());
  const bool kept = type == nrrdTypeUChar || type == nrrdTypeUShort || type == nrrdTypeFloat;
  io_detail::Samples<std::uint8_t> u8;
  io_detail::Samples<std::uint16_t> u16;
  io_detail::Samples<float> f32;
  if (type == nrrdTypeUChar) {
    u8 = io_detail::allocate_samples<std::uint8_t>(path, count);
  } else if (type == nrrdTypeUShort) {
    u16 = io_detail::allocate_samples<std::uint16_t>(path, count);
  } else {
    f32 = io_detail::allocate_samples<float>(path, count);
  }
  {
    std::unique_ptr<NrrdIoState, IoStateNixer> data_nio(nrrdIoStateNew());
    if (!data_nio) fail(ErrorCategory::out_of_host_memory, path, "cannot allocate a teem state");
    DataFiles files;
    teem.load(nrrd.get(), path, data_nio.get(), files);
  }
  const Nrrd& n = *nrrd;
  std::size_t loaded = n.data != nullptr && n.type == type ? 1 : 0;
  for (unsigned int a = 0; a < n.dim; ++a) loaded *= n.axis[a].size;
  if (loaded != count) fail(ErrorCategory::io, path, "changed while it was being read");
  switch (type) {
    case nrrdTypeUChar:
      std::memcpy(u8.begin(), n.data, count);
      break;
    case nrrdTypeUShort:
      std::memcpy(u16.begin(), n.data, count * 2);
      break;
    case nrrdTypeFloat:
      std::memcpy(f32.begin(), n.data, count * 4);
      break;
    case nrrdTypeChar:
      to_float<std::int8_t>(n.data, count, f32.begin());
      break;
    case nrrdTypeShort:
      to_float<std::int16_t>(n.data, count, f32.begin());
      break;
    case nrrdTypeInt:
      to_float<std::int32_t>(n.data, count, f32.begin());
      break;
    case nrrdTypeUInt:
      to_float<std::uint32_t>(n.data, count, f32.begin());
      break;
    case nrrdTypeLLong:
      to_float<std::int64_t>(n.data, count, f32.begin());
      break;
    case nrrdTypeULLong:
      to_float<std::uint64_t>(n.data, count, f32.begin());
      break;
    default:
      to_float<double>(n.data, count, f32.begin());
      break;
  }
  // Header fields stay for the spacing below; teem's copy of the samples goes now.
  std::free(nrrd->data);
  nrrd->data = nullptr;
  teem_buffer.release();
  if (type == nrrdTypeUChar) {
    out.volume = u8.to_volume(dims);
  } else if (type == nrrdTypeUShort) {
    out.volume = u16.to_volume(dims);
  } else {
    out.volume = f32.to_volume(dims);
    if (!kept) {
      out.warnings.push_back(io_detail::conversion_warning(path, "the data", out.stored_type));
    }
  }

  // Spacing per axis: "spacings", or the length of "space directions".
  double spacing[3] = {1.0, 1.0, 1.0};
  double scale[3] = {0.0, 0.0, 0.0};
  std::string units[3];
  bool any = false;
  for (unsigned int a = 0; a < dim && a < 3; ++a) {
    double s = 0.0;
    double direction[NRRD_SPACE_DIM_MAX];
    const int status = nrrdSpacingCalculate(&n, a, &s, direction);
    if (status == nrrdSpacingStatusScalarNoSpace || status == nrrdSpacingStatusScalarWithSpace ||
        status == nrrdSpacingStatusDirection) {
      spacing[a] = std::abs(s);  // a negative spacing only flips the axis
      any = true;
      const char* unit = status == nrrdSpacingStatusDirection && a < n.spaceDim ? n.spaceUnits[a]
                                                                                : n.axis[a].units;
      scale[a] = micrometres_per(unit);
      if (unit != nullptr) units[a] = unit;
      out.spacing_source[a] = SpacingSource::file;
    }
  }
  if (any) {
    // Convert to µm only when every spaced axis states a known unit, so the ratios stay right.
    bool all_known = true;
    for (unsigned int a = 0; a < dim && a < 3; ++a) all_known = all_known && scale[a] > 0.0;
    out.file_spacing = {static_cast<float>(spacing[0]), static_cast<float>(spacing[1]),
                        static_cast<float>(spacing[2])};
    bool one_unit = true;
    for (unsigned int a = 1; a < dim && a < 3; ++a) one_unit = one_unit && units[a] == units[0];
    if (one_unit) out.file_unit = units[0];
    if (all_known) {
      for (unsigned int a = 0; a < dim && a < 3; ++a) spacing[a] *= scale[a];
    }
    out.spacing_from_file = true;
  }
  out.spacing_origin = "axis spacings";
  const std::size_t warnings_before = out.warnings.size();
  out.spacing = io_detail::usable_spacing(path, "axis spacings (x, y, z)", spacing[0], spacing[1],
                                          spacing[2], out.warnings);
  if (out.warnings.size() != warnings_before) {
    out.spacing_source = {SpacingSource::none, SpacingSource::none, SpacingSource::none};
  }
  out.layout.kind = "NRRD";
  const char* axis_names[] = {"x", "y", "z"};
  for (unsigned int a = 0; a < dim && a < 3; ++a) {
    out.layout.shape.push_back({axis_names[a], n.axis[a].size});
  }
  return out;
}

void write_nrrd(const fs::path& path, const Volume& volume, const Vec3* spacing_xyz, bool gzip) {
  TeemCall teem;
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
