// SPEC §9 image utilities and frame finishing (see include/volren/image_ops.hpp for why alpha is
// left alone).
#include "volren/image_ops.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "volren/error.hpp"

namespace volren {

namespace {

// Non-finite colours are rejected: one Inf would turn the whole normalized image into zeros or
// NaN.
template <class T>
void extend_range(std::span<const T> values, int channels, const char* argument,
                  ColorRange& range) {
  if (channels != 1 && channels != 3 && channels != 4) {
    throw Error(ErrorCategory::invalid_argument, "channels",
                "must be 1, 3 or 4, got " + std::to_string(channels));
  }
  const std::size_t group = static_cast<std::size_t>(channels);
  const std::size_t colours = std::min<std::size_t>(group, 3);
  std::size_t nonfinite = 0;
  for (std::size_t i = 0; i + colours <= values.size(); i += group) {
    for (std::size_t c = 0; c < colours; ++c) {
      const T v = values[i + c];
      if (!std::isfinite(v)) {
        ++nonfinite;
        continue;
      }
      const double d = static_cast<double>(v);
      if (d < range.min) range.min = d;
      if (d > range.max) range.max = d;
    }
  }
  if (nonfinite > 0) {
    throw Error(ErrorCategory::invalid_argument, argument,
                std::to_string(nonfinite) +
                    " colour values are NaN or Inf; normalization needs finite values");
  }
}

template <class T>
void apply_range_to(std::span<T> values, int channels, const ColorRange& range) {
  if (channels != 1 && channels != 3 && channels != 4) {
    throw Error(ErrorCategory::invalid_argument, "channels",
                "must be 1, 3 or 4, got " + std::to_string(channels));
  }
  // An empty range (no pixels, or M == m) maps everything to 0 rather than dividing by 0.
  const bool degenerate = !(range.max > range.min);
  const double offset = range.min >= 0.0 ? 0.0 : range.min;
  const double scale = degenerate ? 0.0 : 1.0 / (range.max - offset);
  const std::size_t group = static_cast<std::size_t>(channels);
  const std::size_t colours = std::min<std::size_t>(group, 3);
  for (std::size_t i = 0; i + colours <= values.size(); i += group) {
    for (std::size_t c = 0; c < colours; ++c) {
      T& v = values[i + c];
      v = degenerate ? T(0) : static_cast<T>((static_cast<double>(v) - offset) * scale);
    }
  }
}

void check_same_size(const Image& image, const std::string& argument, const Image& first,
                     const std::string& first_name) {
  if (image.width != first.width || image.height != first.height) {
    throw Error(ErrorCategory::invalid_argument, argument,
                "is " + std::to_string(image.width) + "x" + std::to_string(image.height) + " but " +
                    first_name + " is " + std::to_string(first.width) + "x" +
                    std::to_string(first.height));
  }
}

}  // namespace

void validate_image(const Image& image, const char* argument) {
  if (image.width < 1 || image.height < 1) {
    throw Error(ErrorCategory::invalid_argument, argument,
                "width and height must be >= 1, got " + std::to_string(image.width) + "x" +
                    std::to_string(image.height));
  }
  const std::size_t expected = static_cast<std::size_t>(image.width) * image.height * 4;
  if (image.rgba.size() != expected) {
    throw Error(ErrorCategory::invalid_argument, argument,
                "holds " + std::to_string(image.rgba.size()) +
                    " floats; width*height*4 = " + std::to_string(expected));
  }
}

void ColorRange::extend(std::span<const float> values, int channels, const char* argument) {
  extend_range(values, channels, argument, *this);
}

void ColorRange::extend(std::span<const double> values, int channels, const char* argument) {
  extend_range(values, channels, argument, *this);
}

void ColorRange::extend(const Image& image, const char* argument) {
  validate_image(image, argument);
  extend(std::span<const float>(image.rgba), 4, argument);
}

void ColorRange::merge(const ColorRange& other) {
  min = std::min(min, other.min);
  max = std::max(max, other.max);
}

void apply_range(std::span<float> values, int channels, const ColorRange& range) {
  apply_range_to(values, channels, range);
}

void apply_range(std::span<double> values, int channels, const ColorRange& range) {
  apply_range_to(values, channels, range);
}

Image normalize_image(Image image) {
  ColorRange range;
  range.extend(image, "image");
  apply_range(image.rgba, 4, range);
  return image;
}

std::vector<Image> normalize_sequence(std::vector<Image> frames) {
  ColorRange range;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const std::string argument = "frames[" + std::to_string(f) + "]";
    range.extend(frames[f], argument.c_str());
  }
  for (Image& frame : frames) apply_range(frame.rgba, 4, range);
  return frames;
}

Image normalize_with_range(Image image, const ColorRange& range) {
  validate_image(image);
  apply_range(image.rgba, 4, range);
  return image;
}

Image complement(Image image) {
  validate_image(image);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i + c] = 1.0f - image.rgba[i + c];
  }
  return image;
}

Image apply_gamma(Image image, double gamma) {
  validate_image(image);
  if (!std::isfinite(gamma) || gamma <= 0.0) {
    throw Error(ErrorCategory::invalid_argument, "gamma",
                "must be finite and > 0, got " + std::to_string(gamma));
  }
  std::size_t negative = 0;
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
    for (std::size_t c = 0; c < 3; ++c) negative += image.rgba[i + c] < 0.0f ? 1 : 0;
  }
  if (negative > 0) {
    throw Error(ErrorCategory::invalid_argument, "image",
                std::to_string(negative) +
                    " colour values are < 0; gamma needs values >= 0 "
                    "(normalize first)");
  }
  // x^0.5 (the paper's sqrt) is a correctly rounded sqrtf and x^1 is x; other
  // exponents go through pow in double and round once. (pow per value was
  // most of a 240-frame movie's post-processing time.)
  auto each = [&image](auto&& f) {
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
      for (std::size_t c = 0; c < 3; ++c) image.rgba[i + c] = f(image.rgba[i + c]);
    }
  };
  if (gamma == 0.5) {
    each([](float v) { return std::sqrt(v); });
  } else if (gamma != 1.0) {
    each([gamma](float v) { return static_cast<float>(std::pow(static_cast<double>(v), gamma)); });
  }
  return image;
}

Image add_images(const Image& a, const Image& b) {
  validate_image(a, "a");
  validate_image(b, "b");
  check_same_size(b, "b", a, "a");
  Image sum = a;
  for (std::size_t k = 0; k < sum.rgba.size(); ++k) sum.rgba[k] += b.rgba[k];
  return sum;
}

Image add_images(std::span<const Image> images) {
  if (images.empty()) {
    throw Error(ErrorCategory::invalid_argument, "images", "needs at least one image");
  }
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string argument = "images[" + std::to_string(i) + "]";
    validate_image(images[i], argument.c_str());
    check_same_size(images[i], argument, images[0], "images[0]");
  }
  Image sum = images[0];
  for (std::size_t i = 1; i < images.size(); ++i) {
    for (std::size_t k = 0; k < sum.rgba.size(); ++k) sum.rgba[k] += images[i].rgba[k];
  }
  return sum;
}

Image finish_frame(Image frame, const OutputOptions& options, const ColorRange& range) {
  validate_image(frame, "frame");
  switch (options.normalize) {
    case Normalization::none:
      break;
    case Normalization::image:
      frame = normalize_image(std::move(frame));
      break;
    case Normalization::sequence:
      if (range.empty()) {
        throw Error(ErrorCategory::invalid_argument, "range",
                    "sequence normalization needs the range over all frames; it is empty");
      }
      frame = normalize_with_range(std::move(frame), range);
      break;
  }
  if (options.gamma != 1.0) frame = apply_gamma(std::move(frame), options.gamma);
  if (options.complement) frame = complement(std::move(frame));
  return frame;
}

}  // namespace volren
