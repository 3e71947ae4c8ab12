// The CPU backend's result does not depend on the number of worker threads (SPEC §11).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include "volren/camera.hpp"
#include "volren/illumination.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"
#include "volren/volume.hpp"

namespace {

using volren::Dims;
using volren::Volume;

// A smooth two-blob density: lit, partly opaque, with empty space around it.
Volume blobs(Dims n) {
  std::vector<float> d;
  d.reserve(n.count());
  for (std::size_t k = 0; k < n.z; ++k)
    for (std::size_t j = 0; j < n.y; ++j)
      for (std::size_t i = 0; i < n.x; ++i) {
        const double x = (i + 0.5) / n.x, y = (j + 0.5) / n.y, z = (k + 0.5) / n.z;
        const double r1 = (x - 0.4) * (x - 0.4) + (y - 0.45) * (y - 0.45) + (z - 0.5) * (z - 0.5);
        const double r2 = (x - 0.65) * (x - 0.65) + (y - 0.6) * (y - 0.6) + (z - 0.4) * (z - 0.4);
        d.push_back(static_cast<float>(std::exp(-r1 / 0.02) + 0.7 * std::exp(-r2 / 0.01)));
      }
  return Volume::from_vector(n, std::move(d));
}

volren::Image render_with(int threads, const volren::Pass& pass, const volren::Camera& camera) {
  volren::Renderer renderer({.backend = volren::Backend::cpu, .threads = threads});
  // Odd sizes so that tiles and rows do not divide evenly among the threads.
  return renderer.render(pass, camera, 67, 41);
}

TEST(Threads, ImageIsBitIdenticalForAnyThreadCount) {
  volren::Pass pass;
  pass.emission = blobs({20, 18, 16});
  pass.absorption = pass.emission;
  pass.factors.absorption = 12.0f;
  pass.illumination = volren::henyey_greenstein(16, 0.8f);
  pass.lights = {{{0.0f, 8.0f, -8.0f}, {1.0f, 0.9f, 0.8f}},
                 {{5.0f, -2.0f, -3.0f}, {0.2f, 0.3f, 1.0f}}};
  pass.color = {1.0f, 0.8f, 0.6f};
  volren::Camera camera;
  camera.rotate(30, -20, 10);
  camera.distance = 4.0f;

  const volren::Image one = render_with(1, pass, camera);
  // The scene must be non-trivial: many lit pixels with many distinct values, some opaque.
  std::set<float> distinct;
  int opaque = 0;
  for (int y = 0; y < one.height; ++y)
    for (int x = 0; x < one.width; ++x) {
      distinct.insert(one.pixel(x, y)[0]);
      if (one.pixel(x, y)[3] > 0.95f) ++opaque;
    }
  ASSERT_GT(distinct.size(), 500u);
  ASSERT_GT(opaque, 20);

  for (int threads : {2, 7}) {
    const volren::Image other = render_with(threads, pass, camera);
    ASSERT_EQ(other.width, one.width);
    ASSERT_EQ(other.height, one.height);
    ASSERT_EQ(other.rgba.size(), one.rgba.size());
    EXPECT_EQ(std::memcmp(other.rgba.data(), one.rgba.data(), one.rgba.size() * sizeof(float)), 0)
        << "threads = " << threads;
  }
}

}  // namespace
