// The CPU backend's result does not depend on the number of worker threads (SPEC §11); the
// thread count is bounded, and a worker thread that cannot be started is an Error that leaves
// no thread behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>
#include <system_error>
#include <thread>
#include <vector>

#include "cpu/thread_pool.hpp"
#include "volren/camera.hpp"
#include "volren/error.hpp"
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

// pthread_create fails with EAGAIN when the process reaches the system's thread limit or
// cannot map another stack; the starter below does the same after `successes` threads.
TEST(ThreadPool, AWorkerThatCannotStartIsAnErrorAndNoThreadIsLeft) {
  std::atomic<int> started{0};
  std::atomic<int> finished{0};
  const volren::cpu::ThreadPool::ThreadStarter failing = [&](std::function<void()> run) {
    if (started.load() == 3) throw std::system_error(EAGAIN, std::generic_category());
    ++started;
    return std::thread([run = std::move(run), &finished] {
      run();
      ++finished;
    });
  };
  try {
    volren::cpu::ThreadPool pool(8, failing);
    ADD_FAILURE() << "the pool started without its fourth worker";
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::out_of_host_memory);
    EXPECT_EQ(e.argument(), "threads");
    EXPECT_NE(std::string(e.what()).find("cannot start worker thread 5 of 8"), std::string::npos)
        << e.what();
  }
  // The three workers that did start were stopped and joined before the error left the
  // constructor (the caller is thread 1).
  EXPECT_EQ(started.load(), 3);
  EXPECT_EQ(finished.load(), 3);

  // A pool made afterwards works.
  volren::cpu::ThreadPool pool(3);
  std::vector<int> hits(100, 0);
  pool.parallel_for(hits.size(), [&](std::size_t i) { hits[i] += 1; });
  EXPECT_EQ(std::vector<int>(100, 1), hits);
}

TEST(Threads, MoreThreadsThanTheBoundAreRejectedNamingThreads) {
  const unsigned hardware = std::thread::hardware_concurrency();
  const int bound = static_cast<int>(std::min(1024u, std::max(64u, 4u * hardware)));
  EXPECT_EQ(volren::max_cpu_threads(), bound);
  for (int threads : {bound + 1, 100000, INT_MAX}) {
    try {
      volren::Renderer renderer({.backend = volren::Backend::cpu, .threads = threads});
      ADD_FAILURE() << "accepted " << threads << " threads";
    } catch (const volren::Error& e) {
      EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument);
      EXPECT_EQ(e.argument(), "threads");
      EXPECT_NE(std::string(e.what()).find("[0, " + std::to_string(bound) + "]"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
