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

#include <fnmatch.h>
#include <tiffio.h>

#include <algorithm>
#include <cctype>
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
  std::uint16_t samples = 1;  // samples per pixel, interleaved (PLANARCONFIG_CONTIG)

  bool operator==(const PageLayout&) const = default;
  std::size_t sample_bytes() const { return bits / 8u; }
  std::size_t pixel_bytes() const { return sample_bytes() * samples; }
};

PageLayout page_layout(TIFF* tif, const fs::path& path, std::size_t page) {
  PageLayout p;
  std::uint16_t& samples = p.samples;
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
  if (samples == 0) fail(ErrorCategory::io, path, at + " has 0 samples per pixel");
  if (samples > 1 && planar != PLANARCONFIG_CONTIG) {
    fail(ErrorCategory::unsupported, path,
         at + " has " + std::to_string(samples) +
             " samples per pixel stored in separate planes; volren reads interleaved samples "
             "(PlanarConfiguration 1)");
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

// Decodes one page into `out` (width*height pixels of the page's layout, rows top first).
void read_page(TIFF* tif, const fs::path& path, std::size_t page, const PageLayout& p,
               unsigned char* out, Messages& messages) {
  const std::size_t row_bytes = std::size_t{p.width} * p.pixel_bytes();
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
        static_cast<std::uint64_t>(tile_bytes) < std::uint64_t{tile_w} * tile_h * p.pixel_bytes()) {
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
            std::size_t{std::min(tile_w, p.width - x0)} * p.pixel_bytes();
        for (std::uint32_t r = 0; r < rows; ++r) {
          std::memcpy(out + (std::size_t{y0} + r) * row_bytes + std::size_t{x0} * p.pixel_bytes(),
                      tile.data() + std::size_t{r} * tile_w * p.pixel_bytes(), cols_bytes);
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
  const std::uint64_t sample = p.pixel_bytes();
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
  std::optional<long long> images, channels, slices, frames;
  std::string unit;  // "micron", "mm", ...; empty when not given
  bool hyperstack = false;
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
    } else if (key == "images" || key == "channels" || key == "slices" || key == "frames") {
      const long long v = std::strtoll(value.c_str(), &end, 10);
      if (end == value.c_str()) continue;
      (key == "images"     ? info.images
       : key == "channels" ? info.channels
       : key == "slices"   ? info.slices
                           : info.frames) = v;
    } else if (key == "unit") {
      info.unit = value;
    } else if (key == "hyperstack") {
      info.hyperstack = value == "true";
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

namespace {

// One TIFF file open for reading, with its page count and size. Heap-allocated so that the
// handlers' pointer to `messages` stays valid.
struct OpenTiff {
  fs::path path;
  Messages messages;
  TiffPtr tif;
  tdir_t pages = 0;
  std::uint64_t file_bytes = 0;
};

std::unique_ptr<OpenTiff> open_for_reading(const fs::path& path) {
  io_detail::require_readable_file(path);
  auto t = std::make_unique<OpenTiff>();
  t->path = path;
  t->tif = open_tiff(path, "r", t->messages);
  if (!t->tif) fail(ErrorCategory::io, path, "cannot open as TIFF (" + reason(t->messages) + ")");
  t->pages = TIFFNumberOfDirectories(t->tif.get());
  if (t->pages == 0) fail(ErrorCategory::io, path, "has no pages (" + reason(t->messages) + ")");
  // Counting walks the whole page chain: a damaged or cut chain shows up here.
  if (!t->messages.errors.empty()) {
    fail(ErrorCategory::io, path,
         "cannot follow its chain of pages (truncated?) (" + reason(t->messages) + ")");
  }
  if (!TIFFSetDirectory(t->tif.get(), 0)) {
    fail(ErrorCategory::io, path, "cannot read page 0 (" + reason(t->messages) + ")");
  }
  std::error_code ec;
  t->file_bytes = fs::file_size(path, ec);
  if (ec) fail(ErrorCategory::io, path, "cannot get its size (" + ec.message() + ")");
  return t;
}

std::string layout_text(const PageLayout& p) {
  std::string t =
      std::to_string(p.width) + "x" + std::to_string(p.height) + " " + type_name(p.format, p.bits);
  if (p.samples > 1) t += " with " + std::to_string(p.samples) + " samples per pixel";
  return t;
}

// Visits every page of `t` in order, from page 0, after checking that its layout is `first`'s
// (the first page of the stack, or of the first slice file: `first_where` names it).
template <class Visit>
void walk_pages(OpenTiff& t, const PageLayout& first, const std::string& first_where,
                Visit&& visit) {
  if (!TIFFSetDirectory(t.tif.get(), 0)) {
    fail(ErrorCategory::io, t.path, "cannot re-read page 0 (" + reason(t.messages) + ")");
  }
  for (std::size_t page = 0; page < t.pages; ++page) {
    const std::size_t guesses_before = t.messages.guessed_byte_counts;
    if (page > 0 && !TIFFReadDirectory(t.tif.get())) {
      fail(ErrorCategory::io, t.path,
           "cannot read page " + std::to_string(page) + " (" + reason(t.messages) + ")");
    }
    // Page 0 was read when the file was opened.
    check_guessed_byte_counts(t.messages, page == 0 ? 0 : guesses_before, t.path, page);
    const PageLayout p = page_layout(t.tif.get(), t.path, page);
    if (!(p == first)) {
      fail(ErrorCategory::invalid_argument, t.path,
           "page " + std::to_string(page) + " is " + layout_text(p) + " but " + first_where +
               " is " + layout_text(first) + "; all pages of a stack must match");
    }
    visit(page);
  }
}

// Copies sample `sample` of each of `count` pixels of `p` from `in` to `out` (packed).
void extract_sample(const PageLayout& p, const unsigned char* in, std::size_t count,
                    std::size_t sample, unsigned char* out) {
  const std::size_t bytes = p.sample_bytes();
  const std::size_t stride = p.pixel_bytes();
  for (std::size_t i = 0; i < count; ++i) {
    std::memcpy(out + i * bytes, in + i * stride + sample * bytes, bytes);
  }
}

// Which file and page holds each z slice of the volume picked.
struct Plan {
  std::vector<fs::path> files;
  // z_of_page[f][k]: the z slice page k of file f is, or -1 when the page is not read.
  std::vector<std::vector<long long>> z_of_page;
  std::size_t depth = 0;
  std::size_t sample = 0;  // the sample of each pixel read (RGB pages)
};

bool has_wildcard(const fs::path& path) {
  return path.filename().string().find_first_of("*?[") != std::string::npos;
}

// Natural number order: runs of digits compare by value ("img_2" < "img_10").
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i])) != 0;
    const bool db = std::isdigit(static_cast<unsigned char>(b[j])) != 0;
    if (da && db) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      std::size_t zi = i, zj = j;  // leading zeros do not change the value
      while (zi + 1 < ei && a[zi] == '0') ++zi;
      while (zj + 1 < ej && b[zj] == '0') ++zj;
      if (ei - zi != ej - zj) return ei - zi < ej - zj;
      const int c = a.compare(zi, ei - zi, b, zj, ej - zj);
      if (c != 0) return c < 0;
      i = ei;
      j = ej;
      continue;
    }
    if (a[i] != b[j]) return a[i] < b[j];
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

std::string lower_ascii(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<fs::path> tiff_slice_files(const fs::path& path) {
  std::error_code ec;
  const bool folder = fs::is_directory(path, ec);
  if (!folder && (!has_wildcard(path) || fs::exists(fs::symlink_status(path, ec)))) {
    return {path};
  }
  const fs::path dir = folder ? path : (path.has_parent_path() ? path.parent_path() : ".");
  const std::string pattern = folder ? std::string() : path.filename().string();
  if (!fs::is_directory(dir, ec)) {
    fail(ErrorCategory::io, path, "folder " + dir.string() + " does not exist");
  }
  std::vector<std::string> names;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (folder) {
      const std::string l = lower_ascii(name);
      const bool tiff = (l.size() > 4 && l.compare(l.size() - 4, 4, ".tif") == 0) ||
                        (l.size() > 5 && l.compare(l.size() - 5, 5, ".tiff") == 0);
      if (!tiff || name[0] == '.') continue;
    } else if (fnmatch(pattern.c_str(), name.c_str(), FNM_PERIOD) != 0) {
      continue;
    }
    names.push_back(name);
  }
  if (ec) fail(ErrorCategory::io, path, "cannot list " + dir.string() + " (" + ec.message() + ")");
  if (names.empty()) {
    fail(ErrorCategory::io, path,
         folder ? "folder holds no .tif/.tiff files" : "no file matches " + pattern);
  }
  std::sort(names.begin(), names.end(), natural_less);
  std::vector<fs::path> files;
  files.reserve(names.size());
  for (const std::string& n : names) files.push_back(dir / n);
  return files;
}

LoadedVolume read_tiff_stack(const fs::path& path, const VolumePick& pick) {
#if TIFFLIB_VERSION < 20221213
  std::lock_guard<std::mutex> lock(tiff_mutex());
#endif
  if (pick.index) {
    throw Error(ErrorCategory::invalid_argument, "index",
                path.string() + ": TIFF files are picked by \"channel\" and \"time\"; " +
                    "\"index\" is for HDF5 datasets");
  }
  std::error_code ec;
  const bool slices = fs::is_directory(path, ec) || (has_wildcard(path) && !fs::exists(path, ec));
  Plan plan;
  plan.files = slices ? tiff_slice_files(path) : std::vector<fs::path>{path};
  LoadedVolume out;
  FileLayout& layout = out.layout;
  const bool first_when_unset = pick.first_when_unset;

  std::unique_ptr<OpenTiff> first_file = open_for_reading(plan.files.front());
  OpenTiff& t0 = *first_file;
  const PageLayout first = page_layout(t0.tif.get(), t0.path, 0);
  const ImageJInfo imagej = parse_imagej(t0.tif.get());
  const std::string first_where =
      slices ? "page 0 of " + plan.files.front().string() : std::string("page 0");
  layout.samples_per_pixel = first.samples;
  layout.pages = slices ? plan.files.size() : t0.pages;

  std::size_t channels = 1, frames = 1;
  if (slices) {
    if (t0.pages != 1) {
      fail(ErrorCategory::invalid_argument, t0.path,
           "has " + std::to_string(t0.pages) +
               " pages; each file of a folder of slices must be one 2-D image");
    }
    layout.kind = "TIFF slices";
    plan.depth = plan.files.size();
    for (const fs::path& f : plan.files) layout.slice_files.push_back(f.string());
  } else {
    const long long pages = static_cast<long long>(t0.pages);
    // ImageJ writes stacks over 4 GiB as one page followed by the raw data of the others.
    if (imagej.images && *imagej.images > pages) {
      fail(ErrorCategory::unsupported, path,
           "ImageJ description says images=" + std::to_string(*imagej.images) +
               " but the file has " + std::to_string(pages) +
               " pages (ImageJ's contiguous layout for stacks over 4 GiB is not supported)");
    }
    const long long c = imagej.channels.value_or(1);
    const long long f = imagej.frames.value_or(1);
    const long long images = imagej.images.value_or(pages);
    if (c < 1 || f < 1 || (imagej.slices && *imagej.slices < 1)) {
      fail(ErrorCategory::invalid_argument, path,
           "ImageJ description has channels=" + std::to_string(c) +
               ", frames=" + std::to_string(f) + "; each must be >= 1");
    }
    const long long z = imagej.slices.value_or(images / (c * f));
    if (c > 1 || f > 1) {
      if (c * z * f != images) {
        fail(ErrorCategory::invalid_argument, path,
             "ImageJ description says channels=" + std::to_string(c) +
                 ", slices=" + std::to_string(z) + ", frames=" + std::to_string(f) + " (" +
                 std::to_string(c * z * f) + " images) but images=" + std::to_string(images));
      }
      if (first.samples > 1 && c > 1) {
        fail(ErrorCategory::unsupported, path,
             "is an ImageJ hyperstack of " + std::to_string(c) + " channels whose pages have " +
                 std::to_string(first.samples) +
                 " samples per pixel; volren reads channels or samples, not both");
      }
      channels = static_cast<std::size_t>(c);
      frames = static_cast<std::size_t>(f);
      plan.depth = static_cast<std::size_t>(z);
      layout.kind = "ImageJ hyperstack";
      layout.shape = {{"c", channels}, {"z", plan.depth}, {"t", frames}};
    } else {
      if (imagej.images && *imagej.images < pages) {
        out.warnings.push_back(
            path.string() + ": ImageJ description says images=" + std::to_string(*imagej.images) +
            " but the file has " + std::to_string(pages) + " pages; reading all pages");
      }
      plan.depth = t0.pages;
      layout.kind = "TIFF stack";
    }
  }
  if (layout.shape.empty()) {
    layout.shape = {{"z", plan.depth}};
  }
  if (first.samples > 1) layout.shape.push_back({"samples", first.samples});
  layout.channels = first.samples > 1 ? first.samples : channels;
  layout.times = frames;
  const std::size_t channel = io_detail::picked_index(
      path, pick.channel, layout.channels, "channel",
      first.samples > 1 ? "samples per pixel" : "channels (ImageJ)", first_when_unset);
  const std::size_t time = io_detail::picked_index(path, pick.time, layout.times, "time",
                                                   "time points (ImageJ frames)", first_when_unset);
  if (layout.channels > 1 || pick.channel) layout.picked.channel = channel;
  if (layout.times > 1 || pick.time) layout.picked.time = time;
  plan.sample = first.samples > 1 ? channel : 0;

  plan.z_of_page.resize(plan.files.size());
  if (slices) {
    for (auto& zs : plan.z_of_page) zs.assign(1, -1);
    for (std::size_t z = 0; z < plan.depth; ++z) plan.z_of_page[z][0] = static_cast<long long>(z);
  } else {
    plan.z_of_page[0].assign(t0.pages, -1);
    const std::size_t c_read = first.samples > 1 ? 0 : channel;
    for (std::size_t z = 0; z < plan.depth; ++z) {
      // ImageJ's page order is czt: channel fastest, then slice, then frame.
      const std::size_t page = (time * plan.depth + z) * channels + c_read;
      plan.z_of_page[0][page] = static_cast<long long>(z);
    }
  }

  out.stored_type = type_name(first.format, first.bits);
  const Dims dims = io_detail::checked_dims(path, first.width, first.height, plan.depth);
  const std::size_t page_samples = std::size_t{first.width} * first.height;
  const bool keep = (first.format == SAMPLEFORMAT_UINT && (first.bits == 8 || first.bits == 16)) ||
                    (first.format == SAMPLEFORMAT_IEEEFP && first.bits == 32);
  const bool direct = keep && first.samples == 1;  // pages decode straight into the volume

  // Every page's layout, and the storage of every page read, before the samples are allocated.
  // The claim is what the pages read must decode to.
  const io_detail::Claim claim = io_detail::claim_of(
      path, io_detail::dims_text(dims) + " " + out.stored_type, dims.count(), first.pixel_bytes());
  const auto open_slice = [&](std::size_t f) -> std::unique_ptr<OpenTiff> {
    std::unique_ptr<OpenTiff> t = open_for_reading(plan.files[f]);
    if (t->pages != 1) {
      fail(ErrorCategory::invalid_argument, t->path,
           "has " + std::to_string(t->pages) +
               " pages; each file of a folder of slices must be one 2-D image");
    }
    return t;
  };
  for (std::size_t f = 0; f < plan.files.size(); ++f) {
    std::unique_ptr<OpenTiff> other = f == 0 ? nullptr : open_slice(f);
    OpenTiff& t = f == 0 ? t0 : *other;
    walk_pages(t, first, first_where, [&](std::size_t page) {
      if (plan.z_of_page[f][page] < 0) return;
      const PageStorage storage = page_storage(t.tif.get(), t.path, page, first, t.file_bytes);
      check_page_storage(t.tif.get(), t.path, page, storage, claim, t.messages);
    });
  }

  io_detail::Samples<std::uint8_t> data8;
  io_detail::Samples<std::uint16_t> data16;
  io_detail::Samples<float> data32;
  io_detail::Samples<unsigned char> scratch;  // one decoded page
  io_detail::Samples<unsigned char> single;   // one page's picked sample, packed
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
  }
  if (!direct) {
    scratch = io_detail::allocate_samples<unsigned char>(path, page_samples * first.pixel_bytes());
    if (!keep && first.samples > 1) {
      single =
          io_detail::allocate_samples<unsigned char>(path, page_samples * first.sample_bytes());
    }
  }
  const std::size_t slice_bytes = page_samples * (keep ? first.sample_bytes() : sizeof(float));
  std::vector<std::string> library_warnings;
  for (std::size_t f = 0; f < plan.files.size(); ++f) {
    std::unique_ptr<OpenTiff> other = f == 0 ? nullptr : open_slice(f);
    OpenTiff& t = f == 0 ? t0 : *other;
    walk_pages(t, first, first_where, [&](std::size_t page) {
      const long long z = plan.z_of_page[f][page];
      if (z < 0) return;
      unsigned char* slice = base + static_cast<std::size_t>(z) * slice_bytes;
      if (direct) {
        read_page(t.tif.get(), t.path, page, first, slice, t.messages);
        return;
      }
      read_page(t.tif.get(), t.path, page, first, scratch.begin(), t.messages);
      if (keep) {
        extract_sample(first, scratch.begin(), page_samples, plan.sample, slice);
        return;
      }
      const unsigned char* packed = scratch.begin();
      if (first.samples > 1) {
        extract_sample(first, scratch.begin(), page_samples, plan.sample, single.begin());
        packed = single.begin();
      }
      float* to = reinterpret_cast<float*>(slice);
      if (first.format == SAMPLEFORMAT_IEEEFP && first.bits == 32) {
        std::memcpy(to, packed, page_samples * sizeof(float));
      } else {
        convert_to_float(first, packed, page_samples, to);
      }
    });
    for (const std::string& w : t.messages.warnings) {
      library_warnings.push_back(t.path.string() + ": libtiff: " + w);
    }
  }
  scratch = {};
  single = {};

  // Spacing: the first page's resolution tags and ImageJ's z spacing, in µm for inch/cm units.
  if (!TIFFSetDirectory(t0.tif.get(), 0)) {
    fail(ErrorCategory::io, t0.path, "cannot re-read page 0 (" + reason(t0.messages) + ")");
  }
  float x_res = 0.0f, y_res = 0.0f;
  const bool has_x = TIFFGetField(t0.tif.get(), TIFFTAG_XRESOLUTION, &x_res) == 1;
  const bool has_y = TIFFGetField(t0.tif.get(), TIFFTAG_YRESOLUTION, &y_res) == 1;
  const double scale = unit_scale(t0.tif.get());
  std::uint16_t res_unit = RESUNIT_INCH;
  TIFFGetFieldDefaulted(t0.tif.get(), TIFFTAG_RESOLUTIONUNIT, &res_unit);
  double sx = 1.0, sy = 1.0;
  double fx = 1.0, fy = 1.0, fz = 1.0;  // as the file states them
  const SpacingSource xy = (has_x || has_y) ? SpacingSource::file : SpacingSource::none;
  if (has_x || has_y) {
    fx = 1.0 / static_cast<double>(has_x ? x_res : y_res);
    fy = 1.0 / static_cast<double>(has_y ? y_res : x_res);
    sx = scale * fx;
    sy = scale * fy;
    out.spacing_from_file = true;
  }
  // Without a z spacing the voxels are taken to be cubic (z = x).
  double sz = sx;
  fz = fx;
  SpacingSource zs = xy == SpacingSource::file ? SpacingSource::assumed : SpacingSource::none;
  if (imagej.spacing) {
    fz = *imagej.spacing;
    sz = *imagej.spacing * ((has_x || has_y) ? scale : 1.0);
    out.spacing_from_file = true;
    zs = SpacingSource::file;
  } else if (xy == SpacingSource::file) {
    out.spacing_note = "no z spacing in the file; z = x";
  }
  out.spacing_origin = imagej.spacing ? "resolution tags, ImageJ spacing" : "resolution tags";
  const std::size_t warnings_before = out.warnings.size();
  out.spacing = io_detail::usable_spacing(path, "resolution tags and ImageJ spacing (x, y, z)", sx,
                                          sy, sz, out.warnings);
  if (out.warnings.size() != warnings_before) {
    out.spacing_source = {SpacingSource::none, SpacingSource::none, SpacingSource::none};
    out.spacing_note.clear();
  } else {
    out.spacing_source = {xy, xy, zs};
    out.file_spacing = {static_cast<float>(fx), static_cast<float>(fy), static_cast<float>(fz)};
    if (res_unit == RESUNIT_INCH && (has_x || has_y)) {
      out.file_unit = "inch";
    } else if (res_unit == RESUNIT_CENTIMETER) {
      out.file_unit = "cm";
    } else {
      out.file_unit = imagej.unit;  // ImageJ writes unit "none" and names the unit here
    }
  }

  if (keep && first.bits == 8) {
    out.volume = data8.to_volume(dims);
  } else if (keep && first.bits == 16) {
    out.volume = data16.to_volume(dims);
  } else {
    out.volume = data32.to_volume(dims);
    if (!keep)
      out.warnings.push_back(io_detail::conversion_warning(path, "the stack", out.stored_type));
  }
  for (std::string& w : library_warnings) out.warnings.push_back(std::move(w));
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

LoadedVolume read_tiff_stack(const std::filesystem::path& path, const VolumePick&) {
  io_detail::throw_format_unavailable(path, "TIFF", "libtiff-dev");
}
std::vector<std::filesystem::path> tiff_slice_files(const std::filesystem::path& path) {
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
