// Reading 8-bit RGB PNGs back in tests, through libpng's simplified API (independent of the
// writer's code path).
#pragma once

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace volren::test {

struct Rgb8 {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> data;  ///< RGB, row 0 first
  const std::uint8_t* at(int x, int y) const {
    return data.data() + (static_cast<std::size_t>(y) * width + x) * 3;
  }
  double mean(int c) const {
    double s = 0.0;
    for (std::size_t i = c; i < data.size(); i += 3) s += data[i];
    return s / (static_cast<double>(data.size()) / 3.0);
  }
  int max() const { return data.empty() ? 0 : *std::max_element(data.begin(), data.end()); }
};

/// The file as 8-bit RGB; a test failure (and an empty image) when it cannot be read.
inline Rgb8 read_png(const std::filesystem::path& path) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Rgb8 out;
  if (!png_image_begin_read_from_file(&image, path.string().c_str())) {
    ADD_FAILURE() << "cannot read " << path << ": " << image.message;
    return out;
  }
  image.format = PNG_FORMAT_RGB;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.data.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.data.data(), 0, nullptr)) {
    ADD_FAILURE() << "cannot decode " << path << ": " << image.message;
  }
  return out;
}

}  // namespace volren::test
