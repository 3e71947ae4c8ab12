// Movie output: MP4 (H.264, yuv420p) through libavcodec/libavformat, or numbered PNGs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "volren/image.hpp"

namespace volren {

/// Settings beyond the frame rate.
struct MovieOptions {
  double fps = 24.0;
  /// Number of the first frame of a PNG sequence (frame_%04d.png); later frames count up.
  int first_number = 0;
  /// H.264 constant rate factor (libx264's crf: 0 lossless ... 51 worst; 18 looks lossless).
  int crf = 18;
};

/// Writes frames to `path` (.mp4: H.264; a name containing a printf pattern
/// such as frame_%04d.png: numbered PNGs). Nothing appears at the movie's
/// names before close() succeeds: the MP4 is written to a temporary and
/// renamed, and each PNG of a sequence goes to a temporary of its own, all
/// renamed into place by close() (a sequence cancelled part-way and closed
/// commits the frames added so far). A writer destroyed without close(), or
/// one that fails, removes its temporaries and leaves the files already at
/// those names untouched. Frames are RGB in [0, 1] (values are clamped); odd
/// sizes are padded to even for yuv420p. PNG frames are compressed and
/// written on worker threads (up to 8): a failed frame is reported, naming
/// its file, by a later add_frame() or by close(), and frames_written() waits
/// for the frames in flight and counts those before the first failure.
class MovieWriter {
 public:
  MovieWriter(const std::filesystem::path& path, int width, int height, double fps = 24.0);
  MovieWriter(const std::filesystem::path& path, int width, int height,
              const MovieOptions& options);
  ~MovieWriter();
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  void add_frame(const Image& frame);
  /// An 8-bit PNG of `image` as it is (write_display_png) at `path`, a still that belongs to
  /// the movie: written now to a temporary and renamed into place by close() after the movie,
  /// removed when the movie is not closed or fails.
  void add_companion_png(const std::filesystem::path& path, const Image& image);
  /// Commits the movie (then its companion PNGs); throws Error(io) when the movie cannot be
  /// finished, and for an MP4 without frames.
  void close();
  /// Frames complete so far: encoded (MP4), or written to their temporaries (PNG sequence);
  /// after close() they are the movie's.
  int frames_written() const;
  /// The encoder in use: "libx264" (or another H.264 encoder), "mpeg4" when this build's
  /// libavcodec has no working H.264 encoder, "png" for a PNG sequence.
  std::string encoder() const;
  /// Width and height of the encoded frames (frame size rounded up to even for an MP4).
  int encoded_width() const;
  int encoded_height() const;

  /// True when `path`'s file name holds one printf integer conversion (%d, %04d): a PNG sequence.
  static bool is_sequence_pattern(const std::filesystem::path& path);
  /// The file of frame `number` of a PNG sequence pattern.
  static std::filesystem::path sequence_path(const std::filesystem::path& pattern, int number);
  /// The numbers of the files in the pattern's directory named exactly as sequence_path()
  /// names frames of it, in increasing order.
  static std::vector<int> sequence_numbers(const std::filesystem::path& pattern);
  /// True when this build can write MP4 files (libavcodec/libavformat were found).
  static bool mp4_supported();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// 8-bit RGB PNG of R, G, B as they are, clamped to [0, 1] -- no normalization (frames that were
/// already normalized as a sequence must not be renormalized one by one). Written atomically.
void write_display_png(const std::filesystem::path& path, const Image& image);

}  // namespace volren
