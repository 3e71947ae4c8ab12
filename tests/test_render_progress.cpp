// A scene file without "image" (its size left to the caller, an error naming "image" when
// rendered as it is) and the renderer's progress callback for one render call.
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/volume.hpp"

namespace {

void expect_error(const std::function<void()>& fn, const std::string& argument,
                  const std::string& part) {
  try {
    fn();
    ADD_FAILURE() << "expected volren::Error naming " << argument;
  } catch (const volren::Error& e) {
    EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument) << e.what();
    EXPECT_EQ(e.argument(), argument) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

/// A small volume with structure, so that rays do work.
volren::Volume ramp(float scale) {
  const std::size_t nx = 10, ny = 8, nz = 6;
  std::vector<float> v(nx * ny * nz);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = scale * static_cast<float>(i % 7) / 7.0f;
  return volren::Volume::from_vector({nx, ny, nz}, v);
}

// --- A scene without "image" ---

TEST(SceneImage, MissingImageLeavesTheSizeToTheCaller) {
  const std::string text =
      R"({"volumes": {"c": {"constant": 1}}, "passes": [{"emission": "c", "absorption": "c"}]})";
  volren::Scene s = volren::parse_scene(text, ".");
  EXPECT_EQ(s.width, 0);
  EXPECT_EQ(s.height, 0);
  // Written without "image", and read back the same.
  const std::string written = volren::scene_to_json(s);
  EXPECT_EQ(written.find("\"image\""), std::string::npos) << written;
  EXPECT_EQ(volren::parse_scene(written, ".").width, 0);
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  volren::Renderer renderer(options);
  expect_error([&] { (void)volren::render_frame(renderer, s); }, "image", "no image size");
  s.width = 5;
  s.height = 4;
  const volren::Image img = volren::render_frame(renderer, s);
  EXPECT_EQ(img.width, 5);
  EXPECT_EQ(img.height, 4);
}

// --- Progress of one render ---

/// Renders two passes of w x h with `threads` CPU threads; every progress call and its thread.
struct Seen {
  std::vector<volren::RenderProgress> calls;
  std::vector<std::thread::id> threads;
};
Seen render_two_passes(int threads, int w, int h) {
  Seen seen;
  volren::RendererOptions options;
  options.backend = volren::Backend::cpu;
  options.threads = threads;
  options.progress = [&](const volren::RenderProgress& p) {
    seen.calls.push_back(p);
    seen.threads.push_back(std::this_thread::get_id());
  };
  volren::Renderer renderer(options);
  volren::Pass a, b;
  a.emission = a.absorption = ramp(1.0f);
  b.emission = b.absorption = ramp(2.0f);
  const std::vector<volren::Pass> passes = {a, b};
  (void)renderer.render(passes, volren::Camera{}, w, h);
  return seen;
}

TEST(RenderProgress, OneThreadReportsEveryTileInOrder) {
  // One thread renders the 16 x 16 tiles row by row; after each the count is the pixels of the
  // tiles so far, the first pass's w x h included in the second's.
  const int w = 150, h = 70;  // 10 x 5 tiles, the last column 6 wide, the last row 6 high
  const Seen seen = render_two_passes(1, w, h);
  std::vector<std::int64_t> expected = {0};
  std::int64_t done = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (int ty = 0; ty < 5; ++ty) {
      for (int tx = 0; tx < 10; ++tx) {
        done += std::int64_t{tx == 9 ? 6 : 16} * (ty == 4 ? 6 : 16);
        expected.push_back(done);
      }
    }
  }
  expected.push_back(std::int64_t{w} * h * 2);  // the end, reported by the renderer
  ASSERT_EQ(seen.calls.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(seen.calls[i].done, expected[i]) << "call " << i;
    EXPECT_EQ(seen.calls[i].total, std::int64_t{w} * h * 2) << "call " << i;
  }
}

TEST(RenderProgress, ManyThreadsReportOnTheCallingThreadOnly) {
  const int w = 150, h = 70;
  const Seen seen = render_two_passes(3, w, h);
  const std::int64_t total = std::int64_t{w} * h * 2;
  ASSERT_GE(seen.calls.size(), 2u);
  EXPECT_EQ(seen.calls.front().done, 0);
  EXPECT_EQ(seen.calls.back().done, total);
  for (std::size_t i = 0; i < seen.calls.size(); ++i) {
    EXPECT_EQ(seen.calls[i].total, total);
    EXPECT_LE(seen.calls[i].done, total);
    EXPECT_EQ(seen.threads[i], std::this_thread::get_id());
    if (i > 0) {
      EXPECT_GE(seen.calls[i].done, seen.calls[i - 1].done) << "call " << i;
    }
  }
}

}  // namespace
