// Rendered images: H x W float RGBA, row-major, row 0 first (SPEC §6).
#pragma once

#include <cstddef>
#include <vector>

namespace volren {

struct Image {
  int width = 0;
  int height = 0;
  /// width*height*4 floats: (R, G, B, A) per pixel, linear, premultiplied, unnormalized.
  std::vector<float> rgba;

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0.0f) {}

  float* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
  const float* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
  }
};

}  // namespace volren
