// Off-axis stereo (SPEC §8): two renders through the unchanged camera model with the eye moved
// by +-b along x^, each widened by delta columns so that cropping aligns the image planes.
#include "volren/stereo.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "volren/error.hpp"
#include "volren/image_ops.hpp"

namespace volren {

namespace {

[[noreturn]] void fail(const std::string& argument, const std::string& rule) {
  throw Error(ErrorCategory::invalid_argument, argument, rule);
}

/// Columns [x0, x0 + width) of `image`.
Image crop_columns(const Image& image, int x0, int width) {
  Image out(width, image.height);
  for (int y = 0; y < image.height; ++y) {
    std::copy_n(image.pixel(x0, y), static_cast<std::size_t>(width) * 4, out.pixel(0, y));
  }
  return out;
}

}  // namespace

int stereo_delta(float x_offset, float focal_length, int width) {
  if (!std::isfinite(x_offset) || x_offset < 0.0f) {
    fail("x_offset", "stereo x-offset (eye separation) must be finite and >= 0, got " +
                         std::to_string(x_offset));
  }
  if (!std::isfinite(focal_length) || !(focal_length > 0.0f)) {
    fail("focal_length", "must be finite and > 0, got " + std::to_string(focal_length));
  }
  if (width < 1) fail("width", "must be >= 1, got " + std::to_string(width));
  // Written as SPEC §8 states it; with phi = 2 atan(1/f), 2 f tan(phi/2) is 2, so delta is
  // round(b W / 2): the eye shift in image-plane units (u spans 2 over W pixels).
  const double b = 0.5 * static_cast<double>(x_offset);
  const double phi = 2.0 * std::atan(1.0 / static_cast<double>(focal_length));
  const double delta =
      std::round(b * width / (2.0 * static_cast<double>(focal_length) * std::tan(phi / 2.0)));
  if (delta > static_cast<double>(std::numeric_limits<int>::max() - width)) {
    fail("x_offset", "makes the eye images wider than an int can count");
  }
  return static_cast<int>(delta);
}

StereoPair render_stereo_pair(Renderer& renderer, std::span<const Pass> passes,
                              const Camera& camera, int width, int height, float x_offset,
                              PassCombine combine) {
  if (width < 1 || height < 1) {
    fail("width",
         "image size must be >= 1x1, got " + std::to_string(width) + "x" + std::to_string(height));
  }
  const int delta = stereo_delta(x_offset, camera.focal_length, width);
  const float b = 0.5f * x_offset;
  Camera right = camera;
  right.x_offset = camera.x_offset + b;
  Camera left = camera;
  left.x_offset = camera.x_offset - b;
  const int wide = width + delta;
  const Image right_full = renderer.render(passes, right, wide, height, combine);
  const Image left_full = renderer.render(passes, left, wide, height, combine);
  return {crop_columns(left_full, delta, width), crop_columns(right_full, 0, width)};
}

Image compose_stereo(const StereoPair& pair, StereoMode mode) {
  validate_image(pair.left, "left");
  validate_image(pair.right, "right");
  if (pair.left.width != pair.right.width || pair.left.height != pair.right.height) {
    fail("right", "is " + std::to_string(pair.right.width) + "x" +
                      std::to_string(pair.right.height) + " but left is " +
                      std::to_string(pair.left.width) + "x" + std::to_string(pair.left.height));
  }
  const int w = pair.left.width;
  const int h = pair.left.height;
  if (mode == StereoMode::anaglyph) {
    Image out(w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const float* l = pair.left.pixel(x, y);
        const float* r = pair.right.pixel(x, y);
        float* o = out.pixel(x, y);
        o[0] = l[0];
        o[1] = r[1];
        o[2] = r[2];
        o[3] = 0.5f * (l[3] + r[3]);
      }
    }
    return out;
  }
  Image out(2 * w, h);
  for (int y = 0; y < h; ++y) {
    std::copy_n(pair.left.pixel(0, y), static_cast<std::size_t>(w) * 4, out.pixel(0, y));
    std::copy_n(pair.right.pixel(0, y), static_cast<std::size_t>(w) * 4, out.pixel(w, y));
  }
  return out;
}

Image render_stereo(Renderer& renderer, std::span<const Pass> passes, const Camera& camera,
                    int width, int height, const StereoOptions& options, PassCombine combine) {
  return compose_stereo(
      render_stereo_pair(renderer, passes, camera, width, height, options.x_offset, combine),
      options.mode);
}

}  // namespace volren
