// A program that uses volren as a library (installed, bundled with add_subdirectory, or found
// through pkg-config; examples/cpp_consumer/CMakeLists.txt): renders a scene file, checks the
// image, writes it as a PNG and prints its size and mean alpha.
//
//   volren_consumer SCENE.json OUT.png
//
// Exits 1 when the scene fails to load or render, or when the image is not what the scene asks
// for: its size, finite values with alpha in [0, 1], some opacity but not all (the corner
// pixel's ray misses the volume, so its alpha is exactly 0).
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include <volren/frames.hpp>
#include <volren/io.hpp>
#include <volren/volren.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENE.json OUT.png\n", argv[0]);
    return 2;
  }
  try {
    const volren::SceneFile file = volren::SceneFile::load(argv[1]);
    volren::Renderer renderer;
    const volren::Scene scene = file.scene(file.default_variant(renderer.backend()));
    const volren::Image image = volren::render_frame(renderer, scene);

    bool ok = image.width == scene.width && image.height == scene.height;
    double alpha_sum = 0.0;
    for (std::size_t i = 0; i < image.rgba.size(); ++i) {
      const float v = image.rgba[i];
      ok = ok && std::isfinite(v);
      if (i % 4 == 3) {
        ok = ok && v >= 0.0f && v <= 1.0f;
        alpha_sum += v;
      }
    }
    const double pixels = static_cast<double>(image.width) * image.height;
    const double mean_alpha = pixels > 0 ? alpha_sum / pixels : 0.0;
    ok = ok && mean_alpha > 0.0 && mean_alpha < 1.0 && image.pixel(0, 0)[3] == 0.0f;

    volren::write_png(argv[2], image);
    ok = ok && std::filesystem::file_size(argv[2]) > 0;
    std::printf("%dx%d pixels, mean alpha %.4f, %s backend, wrote %s\n", image.width,
                image.height, mean_alpha, volren::to_string(renderer.backend()), argv[2]);
    if (!ok) {
      std::fprintf(stderr, "volren_consumer: the image is not what %s describes\n", argv[1]);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {  // volren::Error, or the file system's errors
    std::fprintf(stderr, "volren_consumer: %s\n", e.what());
    return 1;
  }
}
