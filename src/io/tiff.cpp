// TIFF through libtiff: multi-page single-channel stacks (the microscopy convention: one page
// per z slice, ImageJ metadata for the z spacing) and 32-bit float RGBA images.
//
// libtiff reports problems through handlers that print to stderr by default. Here every file
// is opened with per-handle handlers (libtiff >= 4.5) that collect the messages instead: the
// errors become volren::Error, the warnings LoadedVolume::warnings (except "unknown tag",
// which every ImageJ stack with private tags would give).
//
// Before the volume is allocated every page's strips or tiles are compared with what they
// must decode to (volume_sources.hpp): uncompressed ones exactly; compressed pages claiming
// more than kMaxDeflateRatio times their stored bytes (no codec but LZMA, ZSTD and the like gets
// there) are decoded once, a strip at a time, to see that they really hold that much.
#include "io/atomic_file.hpp"
#include "io/volume_sources.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

#if VOLREN_HAVE_TIFF

#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace volren {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(ErrorCategory category, const fs::path& file, const std::string& what) {
  throw Error(category, file.string(), what);
}

struct Messages {
  std::string errors;
  std::vector<std::string> warnings;
  // libtiff replaces a StripByteCounts value too small for a single-strip uncompressed page by
  // the page's size and then reads whatever follows the strip; it says so only in a warning.
  std::size_t guessed_byte_counts = 0;
  std::string guess;
};

int collect_error(TIFF*, void* user, const char* module, const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  auto* m = static_cast<Messages*>(user);
  if (m->errors.size() < 1000) {
    if (!m->errors.empty()) m->errors += "; ";
    if (module != nullptr && module[0] != '\0') m->errors += std::string(module) + ": ";
    m->errors += text;
  }
  return 1;  // handled: do not call the global (printing) handler
}

int collect_warning(TIFF*, void* user, const char* module, const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  auto* m = static_cast<Messages*>(user);
  std::string w = (module != nullptr && module[0] != '\0') ? std::string(module) + ": " : "";
  w += text;
  if (w.find("StripByteCounts") != std::string::npos && w.find("Bogus") != std::string::npos) {
    ++m->guessed_byte_counts;
    m->guess = w;
    return 1;
  }
  const bool unknown_tag = w.find("Unknown field with tag") != std::string::npos;
  const bool seen = std::find(m->warnings.begin(), m->warnings.end(), w) != m->warnings.end();
  if (!unknown_tag && !seen && m->warnings.size() < 20) m->warnings.push_back(std::move(w));
  return 1;
}

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffPtr = std::unique_ptr<TIFF, TiffCloser>;

#if TIFFLIB_VERSION >= 20221213
TiffPtr open_tiff(const fs::path& path, const char* mode, Messages& messages) {
  TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
  if (options == nullptr) fail(ErrorCategory::out_of_host_memory, path, "cannot open (no memory)");
  TIFFOpenOptionsSetErrorHandlerExtR(options, collect_error, &messages);
  TIFFOpenOptionsSetWarningHandlerExtR(options, collect_warning, &messages);
  TIFF* tif = TIFFOpenExt(path.string().c_str(), mode, options);
  TIFFOpenOptionsFree(options);
  return TiffPtr(tif);
}
#else
// Older libtiff has only global handlers: silence them while the file is open.
std::mutex& tiff_mutex() {
  static std::mutex m;
  return m;
}
TiffPtr open_tiff(const fs::path& path, const char* mode, Messages&) {
  TIFFSetErrorHandler(nullptr);
  TIFFSetWarningHandler(nullptr);
  return TiffPtr(TIFFOpen(path.string().c_str(), mode));
}
#endif

std::string reason(const Messages& m) {
  return m.errors.empty() ? "libtiff gave no reason" : m.errors;
}

std::string type_name(std::uint16_t format, std::uint16_t bits) {
  switch (format) {
    case SAMPLEFORMAT_INT:
      return "int" + std::to_string(bits);
    case SAMPLEFORMAT_IEEEFP:
      return "float" + std::to_string(bits);
    case SAMPLEFORMAT_COMPLEXINT:
      return "complex int" + std::to_string(bits);
    case SAMPLEFORMAT_COMPLEXIEEEFP:
      return "complex float" + std::to_string(bits);
    default:  // UINT and VOID (untyped) read the same way
      return "uint" + std::to_string(bits);
  }
}

struct PageLayout {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint16_t bits = 0;
  std::uint16_t format = SAMPLEFORMAT_UINT;

  bool operator==(const PageLayout&) const = default;
  std::size_t sample_bytes() const { return bits / 8u; }
};

PageLayout page_layout(TIFF* tif, const fs::path& path, std::size_t page) {
  PageLayout p;
  std::uint16_t samples = 1;
  std::uint16_t planar = PLANARCONFIG_CONTIG;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &p.width) ||
      !TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &p.height)) {
    fail(ErrorCategory::io, path, "page " + std::to_string(page) + " has no image size");
  }
  TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &p.bits);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &samples);
  TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &p.format);
  TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
  const std::string at = "page " + std::to_string(page);
  if (samples != 1) {
    fail(ErrorCategory::unsupported, path,
         at + " has " + std::to_string(samples) +
             " samples per pixel; volumes need single-channel (grey) pages");
  }
  if (p.format == SAMPLEFORMAT_VOID) p.format = SAMPLEFORMAT_UINT;
  const bool numeric = p.format == SAMPLEFORMAT_UINT || p.format == SAMPLEFORMAT_INT ||
                       p.format == SAMPLEFORMAT_IEEEFP;
  const bool sized = p.format == SAMPLEFORMAT_IEEEFP
                         ? (p.bits == 32 || p.bits == 64)
                         : (p.bits == 8 || p.bits == 16 || p.bits == 32 || p.bits == 64);
  if (!numeric || !sized) {
    fail(ErrorCategory::unsupported, path,
         at + " has " + type_name(p.format, p.bits) +
             " samples; expected 8-, 16-, 32- or 64-bit integers or 32-/64-bit floats");
  }
  if (p.width == 0 || p.height == 0) {
    fail(ErrorCategory::invalid_argument, path,
         at + " is " + std::to_string(p.width) + "x" + std::to_string(p.height) + " pixels");
  }
  return p;
}

// Decodes one page into `out` (width*height samples of the page's type, rows top first).
void read_page(TIFF* tif, const fs::path& path, std::size_t page, const PageLayout& p,
               unsigned char* out, Messages& messages) {
  const std::size_t row_bytes = std::size_t{p.width} * p.sample_bytes();
  const auto read_failed = [&](const char* what, std::uint32_t index) {
    fail(ErrorCategory::io, path,
         "page " + std::to_string(page) + ": cannot read " + what + " " + std::to_string(index) +
             " (" + reason(messages) + ")");
  };
  if (TIFFIsTiled(tif)) {
    std::uint32_t tile_w = 0, tile_h = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tile_w);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &tile_h);
    const tmsize_t tile_bytes = TIFFTileSize(tif);
    if (tile_w == 0 || tile_h == 0 || tile_bytes <= 0 ||
        static_cast<std::uint64_t>(tile_bytes) <
            std::uint64_t{tile_w} * tile_h * p.sample_bytes()) {
      fail(ErrorCategory::io, path, "page " + std::to_string(page) + " has a bad tile layout");
    }
    std::vector<unsigned char> tile(static_cast<std::size_t>(tile_bytes));
    for (std::uint32_t y0 = 0; y0 < p.height; y0 += tile_h) {
      for (std::uint32_t x0 = 0; x0 < p.width; x0 += tile_w) {
        const std::uint32_t index = TIFFComputeTile(tif, x0, y0, 0, 0);
        if (TIFFReadEncodedTile(tif, index, tile.data(), tile_bytes) < 0) {
          read_failed("tile", index);
        }
        const std::uint32_t rows = std::min(tile_h, p.height - y0);
        const std::size_t cols_bytes =
            std::size_t{std::min(tile_w, p.width - x0)} * p.sample_bytes();
        for (std::uint32_t r = 0; r < rows; ++r) {
          std::memcpy(out + (std::size_t{y0} + r) * row_bytes + std::size_t{x0} * p.sample_bytes(),
                      tile.data() + std::size_t{r} * tile_w * p.sample_bytes(), cols_bytes);
        }
      }
    }
    return;
  }
  std::uint32_t rows_per_strip = p.height;
  TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rows_per_strip);
  rows_per_strip = std::clamp<std::uint32_t>(rows_per_strip, 1, p.height);
  for (std::uint32_t y0 = 0, strip = 0; y0 < p.height; y0 += rows_per_strip, ++strip) {
    const std::uint32_t rows = std::min(rows_per_strip, p.height - y0);
    const tmsize_t want = static_cast<tmsize_t>(rows * row_bytes);
    const tmsize_t got = TIFFReadEncodedStrip(tif, strip, out + std::size_t{y0} * row_bytes, want);
    if (got < 0) read_failed("strip", strip);
    if (got < want) {
      fail(ErrorCategory::io, path,
           "page " + std::to_string(page) + ": strip " + std::to_string(strip) + " holds " +
               std::to_string(got) + " bytes, expected " + std::to_string(want) +
               " (file truncated?)");
    }
  }
}

// Fails when libtiff guessed the StripByteCounts of the page just read (Messages).
void check_guessed_byte_counts(const Messages& messages, std::size_t before, const fs::path& path,
                               std::size_t page) {
  if (messages.guessed_byte_counts == before) return;
  fail(ErrorCategory::io, path,
       "page " + std::to_string(page) + ": its StripByteCounts are too small for its rows (" +
           messages.guess + "); the data would be read from what follows the strip");
}

// One page's strips (or tiles): their number, and the bytes each must decode to.
struct PageStorage {
  std::vector<std::uint64_t> need;    // decoded bytes of each strip or tile
  std::vector<std::uint64_t> stored;  // its bytes in the file (cut at the end of the file)
  std::uint64_t stored_total = 0;
  std::uint64_t need_total = 0;
};

PageStorage page_storage(TIFF* tif, const fs::path& path, std::size_t page, const PageLayout& p,
                         std::uint64_t file_bytes) {
  PageStorage s;
  const std::string at = "page " + std::to_string(page);
  const std::uint64_t sample = p.sample_bytes();
  std::uint64_t count = 0;
  const bool tiled = TIFFIsTiled(tif) != 0;
  if (tiled) {
    std::uint32_t tw = 0, th = 0;
    TIFFGetField(tif, TIFFTAG_TILEWIDTH, &tw);
    TIFFGetField(tif, TIFFTAG_TILELENGTH, &th);
    if (tw == 0 || th == 0) fail(ErrorCategory::io, path, at + " has a bad tile layout");
    const std::uint64_t across = (std::uint64_t{p.width} + tw - 1) / tw;
    const std::uint64_t down = (std::uint64_t{p.height} + th - 1) / th;
    count = across * down;
    s.need.assign(count, std::uint64_t{tw} * th * sample);
  } else {
    std::uint32_t rows = p.height;
    TIFFGetFieldDefaulted(tif, TIFFTAG_ROWSPERSTRIP, &rows);
    rows = std::clamp<std::uint32_t>(rows, 1, p.height);
    count = (std::uint64_t{p.height} + rows - 1) / rows;
    const std::uint64_t row_bytes = std::uint64_t{p.width} * sample;
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t r = std::min<std::uint64_t>(rows, p.height - i * rows);
      s.need.push_back(r * row_bytes);
    }
  }
  const std::uint64_t have = TIFFNumberOfStrips(tif);
  if (have < count) {
    fail(ErrorCategory::io, path,
         at + " has " + std::to_string(have) + (tiled ? " tiles" : " strips") +
             " but its size needs " + std::to_string(count));
  }
  std::uint64_t* offsets = nullptr;
  std::uint64_t* counts = nullptr;
  if (!TIFFGetField(tif, tiled ? TIFFTAG_TILEOFFSETS : TIFFTAG_STRIPOFFSETS, &offsets) ||
      !TIFFGetField(tif, tiled ? TIFFTAG_TILEBYTECOUNTS : TIFFTAG_STRIPBYTECOUNTS, &counts) ||
      offsets == nullptr || counts == nullptr) {
    fail(ErrorCategory::io, path, at + " has no strip or tile offsets");
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t there = offsets[i] < file_bytes ? file_bytes - offsets[i] : 0;
    const std::uint64_t stored = std::min(counts[i], there);
    s.stored.push_back(stored);
    s.stored_total += stored;
    s.need_total += s.need[i];
  }
  return s;
}

// Compares a page's claim with its strips or tiles (see the top of the file); `claim` is the
// whole stack's, named in the error.
void check_page_storage(TIFF* tif, const fs::path& path, std::size_t page, const PageStorage& s,
                        const io_detail::Claim& claim, Messages& messages) {
  std::uint16_t compression = COMPRESSION_NONE;
  TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
  const std::string unit = TIFFIsTiled(tif) ? "tile " : "strip ";
  const std::string at = "page " + std::to_string(page) + " ";
  if (compression == COMPRESSION_NONE) {
    for (std::size_t i = 0; i < s.need.size(); ++i) {
      if (s.stored[i] < s.need[i]) {
        io_detail::fail_claim(path, claim,
                              at + unit + std::to_string(i) + " holds " +
                                  std::to_string(s.stored[i]) + " of the " +
                                  std::to_string(s.need[i]) + " bytes it must hold");
      }
    }
    return;
  }
  if (s.need_total <= io_detail::times_ratio(s.stored_total, io_detail::kMaxDeflateRatio)) return;
  // Decode every strip once into one strip's worth of memory, keeping nothing.
  const std::uint64_t largest = *std::max_element(s.need.begin(), s.need.end());
  HostMemoryReservation scratch_bytes(static_cast<std::size_t>(largest), path.string());
  std::unique_ptr<unsigned char[]> scratch(new (std::nothrow) unsigned char[largest]);
  if (!scratch) io_detail::throw_allocation_failure(path, static_cast<std::size_t>(largest));
  for (std::size_t i = 0; i < s.need.size(); ++i) {
    const auto want = static_cast<tmsize_t>(s.need[i]);
    const tmsize_t got =
        TIFFIsTiled(tif)
            ? TIFFReadEncodedTile(tif, static_cast<std::uint32_t>(i), scratch.get(), want)
            : TIFFReadEncodedStrip(tif, static_cast<std::uint32_t>(i), scratch.get(), want);
    if (got < want) {
      io_detail::fail_claim(path, claim,
                            at + "holds " + std::to_string(s.stored_total) +
                                " compressed bytes, and its " + unit + std::to_string(i) +
                                " decodes to " + std::to_string(got < 0 ? 0 : got) + " of " +
                                std::to_string(s.need[i]) + " bytes (" + reason(messages) + ")");
    }
  }
}

template <class T>
void convert_page(const unsigned char* in, std::size_t count, float* out) {
  for (std::size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, in + i * sizeof(T), sizeof(T));
    out[i] = static_cast<float>(v);
  }
}

void convert_to_float(const PageLayout& p, const unsigned char* in, std::size_t count, float* out) {
  if (p.format == SAMPLEFORMAT_IEEEFP) {
    if (p.bits == 64) convert_page<double>(in, count, out);
    return;  // 32-bit floats are read in place
  }
  const bool is_signed = p.format == SAMPLEFORMAT_INT;
  switch (p.bits) {
    case 8:
      is_signed ? convert_page<std::int8_t>(in, count, out)
                : convert_page<std::uint8_t>(in, count, out);
      break;
    case 16:
      is_signed ? convert_page<std::int16_t>(in, count, out)
                : convert_page<std::uint16_t>(in, count, out);
      break;
    case 32:
      is_signed ? convert_page<std::int32_t>(in, count, out)
                : convert_page<std::uint32_t>(in, count, out);
      break;
    default:
      is_signed ? convert_page<std::int64_t>(in, count, out)
                : convert_page<std::uint64_t>(in, count, out);
      break;
  }
}

// ImageJ writes "ImageJ=1.53t\nimages=20\nslices=20\nunit=micron\nspacing=2.5\n..." into the
// first page's ImageDescription.
struct ImageJInfo {
  bool present = false;
  std::optional<double> spacing;
  std::optional<long long> images, channels, frames;
};

ImageJInfo parse_imagej(TIFF* tif) {
  ImageJInfo info;
  char* description = nullptr;
  if (!TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &description) || description == nullptr) {
    return info;
  }
  std::istringstream lines{std::string(description)};
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq);
    const std::string value = line.substr(eq + 1);
    if (key == "ImageJ") info.present = true;
    char* end = nullptr;
    if (key == "spacing") {
      const double v = std::strtod(value.c_str(), &end);
      if (end != value.c_str()) info.spacing = v;
    } else if (key == "images" || key == "channels" || key == "frames") {
      const long long v = std::strtoll(value.c_str(), &end, 10);
      if (end == value.c_str()) continue;
      (key == "images" ? info.images : key == "channels" ? info.channels : info.frames) = v;
    }
  }
  if (!info.present) return {};
  return info;
}

// Micrometres per resolution unit: spacing in µm where the file states inch or centimetre.
double unit_scale(TIFF* tif) {
  std::uint16_t unit = RESUNIT_INCH;
  TIFFGetFieldDefaulted(tif, TIFFTAG_RESOLUTIONUNIT, &unit);
  if (unit == RESUNIT_INCH) return 25400.0;
  if (unit == RESUNIT_CENTIMETER) return 10000.0;
  return 1.0;
}

// Strips of about 256 KiB: small enough to stream, large enough to keep the strip table short.
std::uint32_t rows_per_strip(std::size_t row_bytes, std::uint32_t height) {
  const std::size_t rows =
      std::max<std::size_t>(1, (std::size_t{256} << 10) / std::max<std::size_t>(1, row_bytes));
  return static_cast<std::uint32_t>(std::min<std::size_t>(rows, height));
}

void finish(TiffPtr& tif, const fs::path& path, Messages& messages) {
  const bool flushed = TIFFFlush(tif.get()) == 1;
  tif.reset();
  if (!flushed || !messages.errors.empty()) {
    fail(ErrorCategory::io, path, "write failed (" + reason(messages) + ")");
  }
}

void check_size_fits(const fs::path& path, std::size_t width, std::size_t height) {
  if (width > 0xFFFFFFFFu || height > 0xFFFFFFFFu) {
    fail(ErrorCategory::invalid_argument, path,
         "image of " + std::to_string(width) + "x" + std::to_string(height) +
             " pixels is too large for TIFF");
  }
}

}  // namespace

bool have_tiff() noexcept { return true; }

LoadedVolume read_tiff_stack(const fs::path& path) {
#if TIFFLIB_VERSION < 20221213
  std::lock_guard<std::mutex> lock(tiff_mutex());
#endif
  io_detail::require_readable_file(path);
  Messages messages;
  TiffPtr tif = open_tiff(path, "r", messages);
  if (!tif) fail(ErrorCategory::io, path, "cannot open as TIFF (" + reason(messages) + ")");

  const tdir_t pages = TIFFNumberOfDirectories(tif.get());
  if (pages == 0) fail(ErrorCategory::io, path, "has no pages (" + reason(messages) + ")");
  // Counting walks the whole page chain: a damaged or cut chain shows up here.
  if (!messages.errors.empty()) {
    fail(ErrorCategory::io, path,
         "cannot follow its chain of pages (truncated?) (" + reason(messages) + ")");
  }
  if (!TIFFSetDirectory(tif.get(), 0)) {
    fail(ErrorCategory::io, path, "cannot read page 0 (" + reason(messages) + ")");
  }
  const PageLayout first = page_layout(tif.get(), path, 0);
  const ImageJInfo imagej = parse_imagej(tif.get());
  if (imagej.channels.value_or(1) > 1 || imagej.frames.value_or(1) > 1) {
    fail(ErrorCategory::unsupported, path,
         "is an ImageJ hyperstack with " + std::to_string(imagej.channels.value_or(1)) +
             " channels and " + std::to_string(imagej.frames.value_or(1)) +
             " frames; only z stacks (one channel, one frame) are volumes");
  }
  LoadedVolume out;
  // ImageJ writes stacks over 4 GiB as one page followed by the raw data of the others.
  if (imagej.images && *imagej.images > static_cast<long long>(pages)) {
    fail(ErrorCategory::unsupported, path,
         "ImageJ description says images=" + std::to_string(*imagej.images) + " but the file has " +
             std::to_string(pages) +
             " pages (ImageJ's contiguous layout for stacks over 4 GiB is not supported)");
  }
  if (imagej.images && *imagej.images < static_cast<long long>(pages)) {
    out.warnings.push_back(
        path.string() + ": ImageJ description says images=" + std::to_string(*imagej.images) +
        " but the file has " + std::to_string(pages) + " pages; reading all pages");
  }

  out.stored_type = type_name(first.format, first.bits);
  const Dims dims = io_detail::checked_dims(path, first.width, first.height, pages);
  const std::size_t page_samples = std::size_t{first.width} * first.height;
  const bool keep = (first.format == SAMPLEFORMAT_UINT && (first.bits == 8 || first.bits == 16)) ||
                    (first.format == SAMPLEFORMAT_IEEEFP && first.bits == 32);

  // Every page's layout and storage before anything is allocated for the samples.
  std::error_code ec;
  const std::uint64_t file_bytes = fs::file_size(path, ec);
  if (ec) fail(ErrorCategory::io, path, "cannot get its size (" + ec.message() + ")");
  const io_detail::Claim claim = io_detail::claim_of(
      path, io_detail::dims_text(dims) + " " + out.stored_type, dims.count(), first.sample_bytes());
  const auto read_directory = [&](std::size_t page) {
    const std::size_t guesses_before = messages.guessed_byte_counts;
    if (page > 0 && !TIFFReadDirectory(tif.get())) {
      fail(ErrorCategory::io, path,
           "cannot read page " + std::to_string(page) + " (" + reason(messages) + ")");
    }
    // Page 0 was read before (TIFFSetDirectory above).
    check_guessed_byte_counts(messages, page == 0 ? 0 : guesses_before, path, page);
    const PageLayout p = page_layout(tif.get(), path, page);
    if (!(p == first)) {
      fail(ErrorCategory::invalid_argument, path,
           "page " + std::to_string(page) + " is " + std::to_string(p.width) + "x" +
               std::to_string(p.height) + " " + type_name(p.format, p.bits) + " but page 0 is " +
               std::to_string(first.width) + "x" + std::to_string(first.height) + " " +
               type_name(first.format, first.bits) + "; all pages of a stack must match");
    }
  };
  for (std::size_t page = 0; page < pages; ++page) {
    read_directory(page);
    const PageStorage storage = page_storage(tif.get(), path, page, first, file_bytes);
    check_page_storage(tif.get(), path, page, storage, claim, messages);
  }
  if (!TIFFSetDirectory(tif.get(), 0)) {
    fail(ErrorCategory::io, path, "cannot re-read page 0 (" + reason(messages) + ")");
  }

  io_detail::Samples<std::uint8_t> data8;
  io_detail::Samples<std::uint16_t> data16;
  io_detail::Samples<float> data32;
  io_detail::Samples<unsigned char> scratch;
  unsigned char* base = nullptr;
  if (first.bits == 8 && keep) {
    data8 = io_detail::allocate_samples<std::uint8_t>(path, dims.count());
    base = data8.begin();
  } else if (first.bits == 16 && keep) {
    data16 = io_detail::allocate_samples<std::uint16_t>(path, dims.count());
    base = reinterpret_cast<unsigned char*>(data16.begin());
  } else {
    data32 = io_detail::allocate_samples<float>(path, dims.count());
    base = reinterpret_cast<unsigned char*>(data32.begin());
    if (!keep) {
      scratch =
          io_detail::allocate_samples<unsigned char>(path, page_samples * first.sample_bytes());
    }
  }

  for (std::size_t page = 0; page < pages; ++page) {
    if (page > 0) read_directory(page);
    if (keep) {
      read_page(tif.get(), path, page, first, base + page * page_samples * first.sample_bytes(),
                messages);
    } else {
      read_page(tif.get(), path, page, first, scratch.begin(), messages);
      convert_to_float(first, scratch.begin(), page_samples, data32.begin() + page * page_samples);
    }
  }
  scratch = {};

  // Spacing: the first page's resolution tags and ImageJ's z spacing, in µm for inch/cm units.
  if (!TIFFSetDirectory(tif.get(), 0)) {
    fail(ErrorCategory::io, path, "cannot re-read page 0 (" + reason(messages) + ")");
  }
  float x_res = 0.0f, y_res = 0.0f;
  const bool has_x = TIFFGetField(tif.get(), TIFFTAG_XRESOLUTION, &x_res) == 1;
  const bool has_y = TIFFGetField(tif.get(), TIFFTAG_YRESOLUTION, &y_res) == 1;
  const double scale = unit_scale(tif.get());
  double sx = 1.0, sy = 1.0;
  if (has_x || has_y) {
    sx = scale / static_cast<double>(has_x ? x_res : y_res);
    sy = scale / static_cast<double>(has_y ? y_res : x_res);
    out.spacing_from_file = true;
  }
  // Without a z spacing the voxels are taken to be cubic (z = x).
  double sz = sx;
  if (imagej.spacing) {
    sz = *imagej.spacing * ((has_x || has_y) ? scale : 1.0);
    out.spacing_from_file = true;
  }
  out.spacing = io_detail::usable_spacing(path, "resolution tags and ImageJ spacing (x, y, z)", sx,
                                          sy, sz, out.warnings);

  if (keep && first.bits == 8) {
    out.volume = data8.to_volume(dims);
  } else if (keep && first.bits == 16) {
    out.volume = data16.to_volume(dims);
  } else {
    out.volume = data32.to_volume(dims);
    if (!keep)
      out.warnings.push_back(io_detail::conversion_warning(path, "the stack", out.stored_type));
  }
  for (const std::string& w : messages.warnings)
    out.warnings.push_back(path.string() + ": libtiff: " + w);
  return out;
}

void write_tiff_stack(const fs::path& path, const Volume& volume, const Vec3* spacing_xyz) {
#if TIFFLIB_VERSION < 20221213
  std::lock_guard<std::mutex> lock(tiff_mutex());
#endif
  const Dims d = volume.dims();
  check_size_fits(path, d.x, d.y);
  if (spacing_xyz != nullptr) {
    for (float v : {spacing_xyz->x, spacing_xyz->y, spacing_xyz->z}) {
      if (!(std::isfinite(v) && v > 0.0f)) {
        fail(ErrorCategory::invalid_argument, path, "spacing must be finite and > 0 on every axis");
      }
    }
  }
  const std::size_t sample_bytes = bytes_per_sample(volume.type());
  const std::size_t row_bytes = d.x * sample_bytes;
  // Classic TIFF offsets are 32-bit; BigTIFF beyond (with headroom for the directories).
  const bool big = volume.bytes() > (std::size_t{0xF0000000u});

  io_detail::TemporaryOutput out(path);
  Messages messages;
  TiffPtr tif = open_tiff(out.temporary(), big ? "w8" : "w", messages);
  if (!tif) fail(ErrorCategory::io, path, "cannot create (" + reason(messages) + ")");

  std::string description =
      "ImageJ=1.11a\nimages=" + std::to_string(d.z) + "\nslices=" + std::to_string(d.z) + "\n";
  if (spacing_xyz != nullptr) {
    std::ostringstream s;
    s.precision(9);
    s << "unit=micron\nspacing=" << spacing_xyz->z << "\n";
    description += s.str();
  }
  description += "loop=false\n";

  const auto* bytes = static_cast<const unsigned char*>(volume.data());
  std::vector<unsigned char> row(row_bytes);
  for (std::size_t z = 0; z < d.z; ++z) {
    TIFF* t = tif.get();
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(d.x));
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(d.y));
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(sample_bytes * 8));
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(1));
    TIFFSetField(
        t, TIFFTAG_SAMPLEFORMAT,
        static_cast<std::uint16_t>(volume.type() == SampleType::float32 ? SAMPLEFORMAT_IEEEFP
                                                                        : SAMPLEFORMAT_UINT));
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_MINISBLACK));
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(PLANARCONFIG_CONTIG));
    TIFFSetField(t, TIFFTAG_COMPRESSION, static_cast<std::uint16_t>(COMPRESSION_NONE));
    TIFFSetField(t, TIFFTAG_ROWSPERSTRIP,
                 rows_per_strip(row_bytes, static_cast<std::uint32_t>(d.y)));
    if (spacing_xyz != nullptr) {
      TIFFSetField(t, TIFFTAG_XRESOLUTION, 1.0f / spacing_xyz->x);
      TIFFSetField(t, TIFFTAG_YRESOLUTION, 1.0f / spacing_xyz->y);
      TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, static_cast<std::uint16_t>(RESUNIT_NONE));
    }
    if (z == 0) TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
    for (std::size_t y = 0; y < d.y; ++y) {
      // TIFFWriteScanline may modify its buffer (byte swapping, encoding), hence the copy.
      std::memcpy(row.data(), bytes + (z * d.y + y) * row_bytes, row_bytes);
      if (TIFFWriteScanline(t, row.data(), static_cast<std::uint32_t>(y), 0) < 0) {
        fail(ErrorCategory::io, path,
             "write failed at page " + std::to_string(z) + " (" + reason(messages) + ")");
      }
    }
    if (!TIFFWriteDirectory(t)) {
      fail(ErrorCategory::io, path,
           "write failed at page " + std::to_string(z) + " (" + reason(messages) + ")");
    }
  }
  finish(tif, path, messages);
  out.commit();
}

void write_tiff_float(const fs::path& path, const Image& image) {
#if TIFFLIB_VERSION < 20221213
  std::lock_guard<std::mutex> lock(tiff_mutex());
#endif
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    fail(ErrorCategory::invalid_argument, path,
         "image must be at least 1x1 with width*height*4 values, got " +
             std::to_string(image.width) + "x" + std::to_string(image.height) + " with " +
             std::to_string(image.rgba.size()) + " values");
  }
  const std::size_t row_floats = static_cast<std::size_t>(image.width) * 4;
  const bool big = image.rgba.size() * sizeof(float) > std::size_t{0xF0000000u};
  io_detail::TemporaryOutput out(path);
  Messages messages;
  TiffPtr tif = open_tiff(out.temporary(), big ? "w8" : "w", messages);
  if (!tif) fail(ErrorCategory::io, path, "cannot create (" + reason(messages) + ")");
  TIFF* t = tif.get();
  TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(image.width));
  TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(image.height));
  TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, static_cast<std::uint16_t>(32));
  TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, static_cast<std::uint16_t>(4));
  TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, static_cast<std::uint16_t>(SAMPLEFORMAT_IEEEFP));
  TIFFSetField(t, TIFFTAG_PHOTOMETRIC, static_cast<std::uint16_t>(PHOTOMETRIC_RGB));
  TIFFSetField(t, TIFFTAG_PLANARCONFIG, static_cast<std::uint16_t>(PLANARCONFIG_CONTIG));
  TIFFSetField(t, TIFFTAG_COMPRESSION, static_cast<std::uint16_t>(COMPRESSION_NONE));
  // The renderer's colours are premultiplied by coverage (SPEC §6): associated alpha.
  const std::uint16_t extra[1] = {EXTRASAMPLE_ASSOCALPHA};
  TIFFSetField(t, TIFFTAG_EXTRASAMPLES, static_cast<std::uint16_t>(1), extra);
  TIFFSetField(
      t, TIFFTAG_ROWSPERSTRIP,
      rows_per_strip(row_floats * sizeof(float), static_cast<std::uint32_t>(image.height)));
  std::vector<float> row(row_floats);
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(row.data(), image.pixel(0, y), row_floats * sizeof(float));
    if (TIFFWriteScanline(t, row.data(), static_cast<std::uint32_t>(y), 0) < 0) {
      fail(ErrorCategory::io, path,
           "write failed at row " + std::to_string(y) + " (" + reason(messages) + ")");
    }
  }
  if (!TIFFWriteDirectory(t))
    fail(ErrorCategory::io, path, "write failed (" + reason(messages) + ")");
  finish(tif, path, messages);
  out.commit();
}

}  // namespace volren

#else  // !VOLREN_HAVE_TIFF

namespace volren {

bool have_tiff() noexcept { return false; }

LoadedVolume read_tiff_stack(const std::filesystem::path& path) {
  io_detail::throw_format_unavailable(path, "TIFF", "libtiff-dev");
}
void write_tiff_stack(const std::filesystem::path& path, const Volume&, const Vec3*) {
  io_detail::throw_format_unavailable(path, "TIFF", "libtiff-dev");
}
void write_tiff_float(const std::filesystem::path& path, const Image&) {
  io_detail::throw_format_unavailable(path, "TIFF", "libtiff-dev");
}

}  // namespace volren

#endif
