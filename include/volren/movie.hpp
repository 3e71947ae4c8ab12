// Movie output: MP4 (H.264, yuv420p) through libavcodec/libavformat, or numbered PNGs.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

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
/// such as frame_%04d.png: numbered PNGs). The MP4 is written to a temporary
/// name and renamed when close() succeeds; a writer destroyed without close()
/// removes the temporary. Frames are RGB in [0, 1] (values are clamped); odd
/// sizes are padded to even for yuv420p. PNG frames are compressed and
/// written on worker threads (up to 8), each file atomically: a failed frame
/// is reported, naming its file, by a later add_frame() or by close(), and
/// frames_written() waits for the frames in flight and counts those before
/// the first failure.
class MovieWriter {
 public:
  MovieWriter(const std::filesystem::path& path, int width, int height, double fps = 24.0);
  MovieWriter(const std::filesystem::path& path, int width, int height,
              const MovieOptions& options);
  ~MovieWriter();
  MovieWriter(const MovieWriter&) = delete;
  MovieWriter& operator=(const MovieWriter&) = delete;

  void add_frame(const Image& frame);
  void close();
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
