// Image utilities of SPEC §9: normalization (of one image, or with a range taken over a whole
// sequence), complement, gamma, sums of passes, and the finishing of rendered frames for display.
//
// The SPEC §9 rule is written once, in ColorRange and apply_range; everything else here and every
// front end (the frames layer, the PNG writer, the MATLAB toolbox) calls it. All of these work on
// the colour channels R, G, B and leave alpha alone: alpha is coverage (how opaque the volume is
// along the ray), not colour, and normalizing or complementing it would give it a meaning it does
// not have. Inputs are validated (rgba.size() must be width*height*4) and errors are
// volren::Error(invalid_argument).
#pragma once

#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "volren/image.hpp"

namespace volren {

/// Min and max over R, G, B, extended frame by frame (the m, M of SPEC §9). Kept in double, so a
/// range of double values (the MATLAB toolbox's images) is exact too.
struct ColorRange {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();

  /// Extends the range by the colour values of `values`: groups of `channels` values (1: every
  /// value is a colour value; 3: RGB; 4: RGBA, alpha left out). Throws Error(invalid_argument)
  /// naming `argument` on NaN or Inf, counting them.
  void extend(std::span<const float> values, int channels, const char* argument = "image");
  void extend(std::span<const double> values, int channels, const char* argument = "image");
  void extend(const Image& image, const char* argument = "image");
  void merge(const ColorRange& other);
  /// No value was seen yet.
  bool empty() const { return min > max; }
};

/// SPEC §9 with a given range, in place, on the colour values of `values` (grouped as in
/// ColorRange::extend): m >= 0 gives x / M, else (x - m) / (M - m); M == m (or an empty range)
/// gives zeros, never NaN. Computed in double, rounded once.
void apply_range(std::span<float> values, int channels, const ColorRange& range);
void apply_range(std::span<double> values, int channels, const ColorRange& range);

/// m = min, M = max over R, G, B of all pixels, then apply_range. Alpha unchanged.
Image normalize_image(Image image);

/// As normalize_image with m and M taken over all frames together (so a fade stays a fade).
std::vector<Image> normalize_sequence(std::vector<Image> frames);

/// SPEC §9 normalization of R, G, B with a given range (the range of a whole sequence).
Image normalize_with_range(Image image, const ColorRange& range);

/// 1 - x on R, G, B (white backgrounds as in the paper's figures). Alpha unchanged.
Image complement(Image image);

/// x^gamma on R, G, B (gamma = 0.5 is the paper's sqrt). gamma must be finite and > 0 and the
/// colour values >= 0 (normalize first). Alpha unchanged.
Image apply_gamma(Image image, double gamma);

/// Sum of images of equal size, all four channels (passes rendered separately and summed).
Image add_images(const Image& a, const Image& b);
Image add_images(std::span<const Image> images);

/// Throws Error(invalid_argument) naming `argument` unless width, height >= 1 and
/// rgba.size() == width*height*4.
void validate_image(const Image& image, const char* argument = "image");

// --- Finishing rendered frames for display (a scene's "output", docs/animation.md) ---

enum class Normalization {
  none,      ///< values as rendered (then clamped to [0, 1] by the writers)
  image,     ///< each frame by its own min/max (SPEC §9 normalize image)
  sequence,  ///< all frames by the min/max over all of them (SPEC §9 normalize sequence)
};

/// What turns rendered frames into display images: normalize, then x^gamma, then 1 - x. The
/// paper's white-background movie is {sequence, 0.5, true}.
struct OutputOptions {
  Normalization normalize = Normalization::image;
  double gamma = 1.0;  ///< finite, > 0; 0.5 is the paper's sqrt
  bool complement = false;
  /// Movie frame rate; unset = Animation::fps.
  std::optional<double> fps;
  /// Frames (0-based) of an animated scene also written as PNGs next to the movie.
  std::vector<int> png_frames;
};

/// normalize (with `range` for Normalization::sequence; the image's own range for image; none
/// for none), then apply_gamma, then complement. Alpha unchanged; values are not clamped.
Image finish_frame(Image frame, const OutputOptions& options, const ColorRange& range = {});

}  // namespace volren
