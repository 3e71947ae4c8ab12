// Image and volume files: NPY (rendered images), PNG (viewable images) and raw volumes.
//
// Every writer writes to a temporary file next to the target (`<name>.tmp-<pid>.<n>`, with the
// target's permissions) and renames it over the target only once everything was written, so a
// failed write never leaves a truncated file behind and never clobbers an existing good one. Errors
// are volren::Error: category io when a file cannot be opened, read or written, invalid_argument
// when its contents (or the object to be written) break a rule; the message always names the file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "volren/image.hpp"
#include "volren/volume.hpp"

namespace volren {

enum class Endian { little, big };

/// Parses "little" | "big"; throws Error(invalid_argument) naming `argument`.
Endian parse_endian(const std::string& name, const std::string& argument = "endian");

/// NPY v1.0, dtype '<f4', shape (H, W, 4), C order: row 0 first, (R, G, B, A) per pixel.
void write_npy(const std::filesystem::path& path, const Image& image);
/// Reads what write_npy writes; anything but '<f4' of shape (H, W, 4) in C order is an error.
Image read_npy(const std::filesystem::path& path);

/// 8- or 16-bit RGB PNG of the image normalized per SPEC §9 over R, G, B. Alpha (coverage)
/// is neither normalized nor written.
void write_png(const std::filesystem::path& path, const Image& image, int bit_depth = 8);

/// Headerless samples, x fastest (SPEC §1). The file size must be exactly
/// dims.count() * bytes_per_sample(type).
Volume read_raw(const std::filesystem::path& path, Dims dims, SampleType type,
                Endian endian = Endian::little);
/// Writes the volume's samples as they are stored (its own type), little endian.
void write_raw(const std::filesystem::path& path, const Volume& volume);

/// Writes `text` as the whole file, atomically like the other writers (scene files, reports).
void write_text_file(const std::filesystem::path& path, std::string_view text);

/// The whole file as text; Error(io) naming `path` when it is missing, not a regular file, or
/// cannot be read.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace volren
