// PNG output of rendered images (SPEC §14: "the image normalized per §9").
//
// Only R, G, B are written, normalized together (one m, M over the three colour channels) so
// colour ratios survive. Alpha is coverage -- how opaque the volume is along the ray -- not
// colour; the premultiplied colour already carries it, so it is neither normalized nor stored.
// The file carries no gamma chunk: the values are the normalized linear image, as in the paper's
// figures (which apply sqrt explicitly, see image_ops.hpp).
#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/png_file.hpp"
#include "volren/error.hpp"
#include "volren/image_ops.hpp"
#include "volren/io.hpp"

namespace volren {

namespace {

// libpng reports errors through longjmp; everything the jump crosses is plain data, and the
// encoder writes into `bytes`, owned by the caller, so no destructor is skipped.
struct PngSink {
  std::vector<unsigned char>* bytes = nullptr;
  char message[256] = {};
  bool out_of_memory = false;
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  std::snprintf(sink->message, sizeof sink->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}  // the library never prints

void on_png_write(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  try {
    sink->bytes->insert(sink->bytes->end(), data, data + length);
  } catch (...) {
    sink->out_of_memory = true;
    png_error(png, "out of memory while encoding");
  }
}

void on_png_flush(png_structp) {}

// Returns false (with sink.message set) when libpng failed.
bool encode(PngSink& sink, int width, int height, int bit_depth, png_bytep* rows,
            io_detail::PngEffort effort) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_png_error, on_png_warning);
  if (png == nullptr) {
    std::snprintf(sink.message, sizeof sink.message, "cannot create the libpng encoder");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(sink.message, sizeof sink.message, "cannot create the libpng encoder");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &sink, on_png_write, on_png_flush);
  if (effort == io_detail::PngEffort::fast) {
    png_set_compression_level(png, 2);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

namespace io_detail {

void write_rgb_png(const std::filesystem::path& path, int width, int height, int bit_depth,
                   const unsigned char* pixels, PngEffort effort) {
  AtomicFile file(path);
  write_rgb_png(file, width, height, bit_depth, pixels, effort);
  file.commit();
}

void write_rgb_png(AtomicFile& file, int width, int height, int bit_depth,
                   const unsigned char* pixels, PngEffort effort) {
  const std::filesystem::path& path = file.target();
  const std::size_t row_bytes = static_cast<std::size_t>(width) * 3 * (bit_depth / 8);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    // libpng's row pointers are not const, but writing only reads them.
    rows[y] = const_cast<png_bytep>(pixels + static_cast<std::size_t>(y) * row_bytes);
  }
  std::vector<unsigned char> encoded;
  PngSink sink;
  sink.bytes = &encoded;
  if (!encode(sink, width, height, bit_depth, rows.data(), effort)) {
    if (sink.out_of_memory) {
      throw Error(ErrorCategory::out_of_host_memory, path.string(), sink.message);
    }
    throw Error(ErrorCategory::io, path.string(),
                std::string("PNG encoding failed: ") + sink.message);
  }
  file.write(encoded.data(), encoded.size());
  file.finish();
}

}  // namespace io_detail

void write_png(const std::filesystem::path& path, const Image& image, int bit_depth) {
  if (bit_depth != 8 && bit_depth != 16) {
    throw Error(ErrorCategory::invalid_argument, "bit_depth",
                "must be 8 or 16, got " + std::to_string(bit_depth));
  }
  const Image normalized = normalize_image(image);  // validates the image
  const int w = normalized.width;
  const int h = normalized.height;
  const std::size_t bytes_per_channel = bit_depth / 8;
  const std::size_t row_bytes = static_cast<std::size_t>(w) * 3 * bytes_per_channel;
  const double max_code = bit_depth == 8 ? 255.0 : 65535.0;

  // PNG stores 16-bit samples big endian, whatever the host.
  std::vector<unsigned char> pixels(row_bytes * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    unsigned char* row = pixels.data() + static_cast<std::size_t>(y) * row_bytes;
    for (int x = 0; x < w; ++x) {
      const float* p = normalized.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const double v = std::clamp(static_cast<double>(p[c]), 0.0, 1.0);
        const auto code = static_cast<std::uint32_t>(std::lround(v * max_code));
        const std::size_t at = (static_cast<std::size_t>(x) * 3 + c) * bytes_per_channel;
        if (bit_depth == 8) {
          row[at] = static_cast<unsigned char>(code);
        } else {
          row[at] = static_cast<unsigned char>(code >> 8);
          row[at + 1] = static_cast<unsigned char>(code & 0xff);
        }
      }
    }
  }
  io_detail::write_rgb_png(path, w, h, bit_depth, pixels.data());
}

}  // namespace volren
