// The libpng encoder behind every PNG volren writes: write_png (io.hpp; normalized, 8 or 16 bit)
// and write_display_png (movie.hpp; 8 bit, as it is) differ only in how they make the pixels.
#pragma once

#include <filesystem>

namespace volren::io_detail {

class AtomicFile;

/// How hard the encoder compresses. `fast` (zlib level 2, the Sub filter on every row) encodes
/// a case-study frame 3.4-3.8x faster than `compact` (libpng's defaults: level 6, a filter
/// chosen per row) for files about 25 % larger (docs/animation.md); movie PNG sequences use it.
enum class PngEffort { compact, fast };

/// Writes `height` rows of `width` RGB pixels, packed row after row with no padding, as a PNG
/// of `bit_depth` 8 or 16 (16-bit samples big endian, as PNG stores them) to `path`, atomically
/// (AtomicFile: a failed write leaves an existing file intact). No gamma chunk. Throws
/// Error(io) naming `path` when libpng fails or the file cannot be written, and
/// Error(out_of_host_memory) naming `path` when the encoded bytes do not fit in memory.
void write_rgb_png(const std::filesystem::path& path, int width, int height, int bit_depth,
                   const unsigned char* pixels, PngEffort effort = PngEffort::compact);
/// As above, into `file`'s temporary, which is then finished but not committed: the caller
/// renames it into place later (frames of a PNG sequence and a movie's companion PNGs appear
/// when the movie is closed). Errors name `file.target()`.
void write_rgb_png(AtomicFile& file, int width, int height, int bit_depth,
                   const unsigned char* pixels, PngEffort effort = PngEffort::compact);

}  // namespace volren::io_detail
