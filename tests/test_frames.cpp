// The frames layer (volren/frames.hpp): frames of animated scenes, sequences finished into sinks
// with sequence normalization by every strategy, cancellation that keeps the frames it can, and
// render_file's images and movies.
//
// The scene is a constant cube seen head on whose emission factor is keyed linearly over the
// frames with nothing else changing, so every colour value of frame k is f_k times frame 0's: the
// normalized frames are known in closed form from frame 0 alone (f_k / max_j f_j).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Error;
using volren::Image;
using volren::ImageSink;
using volren::Renderer;
using volren::Scene;
using volren::SequenceOptions;
using volren::SequenceReport;
using volren::SequenceStrategy;
using volren::test::ScratchDir;

constexpr int kFrames = 6;

/// Emission factor of frame k: from `from` at frame 0 to `to` at frame kFrames - 1.
double factor(int k, double from, double to) { return from + (to - from) * k / (kFrames - 1); }

Scene fade_scene(double from, double to, const std::string& output = "{}") {
  return volren::parse_scene(
      R"({"image": {"width": 40, "height": 30},
          "volumes": {"v": {"constant": 1.0}},
          "passes": [{"emission": "v", "absorption": "v", "color": [1, 0.5, 0.25]}],
          "animation": {"frames": 6, "keyframes": [
            {"frame": 0, "passes": [{"factors": {"emission": )" +
          std::to_string(from) + R"(}}]},
            {"frame": 5, "passes": [{"factors": {"emission": )" +
          std::to_string(to) + R"(}}]}]},
          "output": )" +
          output + "}",
      {});
}

Renderer cpu() {
  volren::RendererOptions o;
  o.backend = volren::Backend::cpu;
  o.threads = 2;
  return Renderer(o);
}

/// Frame 0 of the fade at factor 1, as rendered (the scene's other frames are multiples of it).
Image unit_frame(Renderer& r) {
  Scene s = fade_scene(1.0, 1.0);
  return r.render(s.passes, s.camera, s.width, s.height);
}

double max_rgb(const Image& img) {
  double m = 0.0;
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    for (int c = 0; c < 3; ++c) m = std::max(m, static_cast<double>(img.rgba[i + c]));
  }
  return m;
}

/// Expects `finished` to be unit * scale / range_max on R, G, B (within float rounding) and
/// alpha as rendered.
void expect_scaled(const Image& finished, const Image& unit, double scale, double range_max,
                   const std::string& what) {
  ASSERT_EQ(finished.rgba.size(), unit.rgba.size()) << what;
  double worst = 0.0;
  for (std::size_t i = 0; i < unit.rgba.size(); ++i) {
    const bool alpha = i % 4 == 3;
    const double expected = alpha ? unit.rgba[i] : unit.rgba[i] * scale / range_max;
    worst = std::max(worst, std::abs(finished.rgba[i] - expected));
  }
  EXPECT_LT(worst, 2e-6) << what;
}

TEST(Frames, SequenceNormalizationMatchesTheClosedFormForEveryStrategy) {
  Renderer r = cpu();
  const Image unit = unit_frame(r);
  const double m = max_rgb(unit);
  ASSERT_GT(m, 0.0);
  const Scene scene = fade_scene(1.0, 0.2);  // animated: normalized as a sequence by default
  ASSERT_EQ(scene.output.normalize, volren::Normalization::sequence);
  std::vector<Image> reference;
  for (SequenceStrategy strategy : {SequenceStrategy::in_memory, SequenceStrategy::render_twice}) {
    ImageSink sink;
    SequenceOptions o;
    o.strategy = strategy;
    const SequenceReport rep = volren::render_sequence(r, scene, sink, o);
    EXPECT_EQ(rep.strategy, strategy);
    EXPECT_EQ(rep.delivered, kFrames);
    EXPECT_FALSE(rep.cancelled);
    EXPECT_EQ(rep.range_frames, kFrames);
    EXPECT_NEAR(rep.range.max, m, 1e-6 * m);  // frame 0 is the brightest
    ASSERT_EQ(sink.frames.size(), static_cast<std::size_t>(kFrames));
    for (int k = 0; k < kFrames; ++k) {
      EXPECT_EQ(sink.numbers[k], k);
      expect_scaled(sink.frames[k], unit, factor(k, 1.0, 0.2), m,
                    std::string(volren::to_string(strategy)) + " frame " + std::to_string(k));
    }
    if (reference.empty()) {
      reference = sink.frames;
    } else {
      for (int k = 0; k < kFrames; ++k) EXPECT_EQ(sink.frames[k].rgba, reference[k].rgba);
    }
  }
}

TEST(Frames, AutomaticStrategyRendersTwiceWhenTheFramesDoNotFit) {
  Renderer r = cpu();
  const Scene scene = fade_scene(1.0, 0.2);
  std::vector<std::string> notes;
  SequenceOptions o;
  o.memory_budget = 40 * 30 * 4 * sizeof(float) * kFrames - 1;  // RGBA kept: one byte short
  o.note = [&](const std::string& n) { notes.push_back(n); };
  ImageSink sink;
  EXPECT_EQ(volren::render_sequence(r, scene, sink, o).strategy, SequenceStrategy::render_twice);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("rendering each twice"), std::string::npos) << notes[0];
  o.memory_budget += 1;
  notes.clear();
  EXPECT_EQ(volren::render_sequence(r, scene, sink, o).strategy, SequenceStrategy::in_memory);
  EXPECT_TRUE(notes.empty());
}

TEST(Frames, CancelledWhileRenderingKeepsTheFramesNormalizedOverThoseSeen) {
  Renderer r = cpu();
  const Image unit = unit_frame(r);
  const double m = max_rgb(unit);
  const Scene scene = fade_scene(0.2, 1.0);  // brightening: the brightest frame is the last seen
  constexpr int kSeen = 3;
  SequenceOptions o;
  int rendered = 0;
  std::vector<std::string> phases;
  o.progress = [&](const volren::SequenceProgress& p) {
    if (phases.empty() || phases.back() != p.phase) phases.push_back(p.phase);
    if (std::string(p.phase) == "rendering") {
      rendered = p.done;
      EXPECT_EQ(p.total, kFrames);
    } else {
      EXPECT_EQ(p.total, kSeen);  // writing the frames rendered
    }
  };
  o.cancelled = [&] { return rendered >= kSeen; };
  ImageSink sink;
  const SequenceReport rep = volren::render_sequence(r, scene, sink, o);
  EXPECT_TRUE(rep.cancelled);
  EXPECT_EQ(rep.delivered, kSeen);
  EXPECT_EQ(rep.range_frames, kSeen);
  EXPECT_EQ(phases, (std::vector<std::string>{"rendering", "writing"}));
  ASSERT_EQ(sink.frames.size(), static_cast<std::size_t>(kSeen));
  const double seen_max = factor(kSeen - 1, 0.2, 1.0);
  for (int k = 0; k < kSeen; ++k) {
    expect_scaled(sink.frames[k], unit, factor(k, 0.2, 1.0), seen_max * m,
                  "frame " + std::to_string(k));
  }
  EXPECT_NEAR(max_rgb(sink.frames[kSeen - 1]), 1.0, 1e-6);
}

TEST(Frames, CancelledRenderTwiceKeepsOnlyFramesOfTheSecondPass) {
  Renderer r = cpu();
  const Scene scene = fade_scene(0.2, 1.0);
  SequenceOptions o;
  o.strategy = SequenceStrategy::render_twice;
  std::string stop_in;
  int done = 0;
  std::string phase;
  o.progress = [&](const volren::SequenceProgress& p) {
    phase = p.phase;
    done = p.done;
  };
  o.cancelled = [&] { return phase == stop_in && done >= 2; };
  for (const char* pass : {"pass 1/2", "pass 2/2"}) {
    stop_in = pass;
    phase.clear();
    ImageSink sink;
    const SequenceReport rep = volren::render_sequence(r, scene, sink, o);
    EXPECT_TRUE(rep.cancelled) << pass;
    // In the first pass the range is not complete, so nothing can be finished; in the second
    // the frames written so far carry the whole sequence's range.
    EXPECT_EQ(rep.delivered, stop_in == "pass 1/2" ? 0 : 2) << pass;
    EXPECT_EQ(sink.frames.size(), static_cast<std::size_t>(rep.delivered));
  }
}

TEST(Frames, PerImageNormalizationAndRanges) {
  Renderer r = cpu();
  const Scene scene = fade_scene(1.0, 0.2, R"({"normalize": "image"})");
  ImageSink sink;
  SequenceOptions o;
  o.first = 2;
  o.last = 5;
  const SequenceReport rep = volren::render_sequence(r, scene, sink, o);
  EXPECT_FALSE(rep.sequence_normalized);
  EXPECT_EQ(sink.numbers, (std::vector<int>{2, 3, 4}));
  for (const Image& f : sink.frames) EXPECT_NEAR(max_rgb(f), 1.0, 1e-6);
  for (auto [first, last] : {std::pair{-1, 3}, {3, 3}, {0, 7}, {6, -1}}) {
    o.first = first;
    o.last = last;
    try {
      (void)volren::render_sequence(r, scene, sink, o);
      ADD_FAILURE() << first << ":" << last << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.argument(), "frames");
      EXPECT_EQ(e.category(), volren::ErrorCategory::invalid_argument);
    }
  }
  EXPECT_THROW((void)volren::render_frame(r, scene, kFrames), Error);
}

TEST(Frames, FrameWidthAndStereo) {
  Scene s = fade_scene(1.0, 1.0);
  EXPECT_EQ(volren::frame_width(s), 40);
  EXPECT_EQ(volren::frame_count(s), kFrames);
  s.stereo = volren::StereoOptions{volren::StereoMode::side_by_side, 0.06f};
  EXPECT_EQ(volren::frame_width(s), 80);
  Renderer r = cpu();
  const Image img = volren::render_frame(r, s, 1);
  EXPECT_EQ(img.width, 80);
  EXPECT_EQ(img.height, 30);
  s.animation.reset();
  EXPECT_EQ(volren::frame_count(s), 1);
}

TEST(Frames, RenderFileWritesImagesAndMovies) {
  ScratchDir dir;
  Renderer r = cpu();
  const Scene scene = fade_scene(1.0, 0.2);
  volren::RenderFileOptions o;
  o.frame = 3;
  std::vector<std::string> notes;
  o.sequence.note = [&](const std::string& n) { notes.push_back(n); };
  // .npy: frame 3 as rendered, unprocessed.
  const auto npy = volren::render_file(r, scene, dir / "f3.npy", o);
  EXPECT_EQ(npy.kind, volren::OutputKind::npy);
  EXPECT_EQ(volren::read_npy(dir / "f3.npy").rgba, volren::render_frame(r, scene, 3).rgba);
  // .png of a sequence-normalized scene: normalized by its own range, with a note.
  (void)volren::render_file(r, scene, dir / "f3.png", o);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("one frame is normalized by its own range"), std::string::npos);
  // A PNG sequence of frames 1..3, numbered from 1.
  o.sequence.first = 1;
  o.sequence.last = 4;
  const auto movie = volren::render_file(r, scene, dir / "m_%02d.png", o);
  EXPECT_EQ(movie.kind, volren::OutputKind::png_sequence);
  EXPECT_EQ(movie.sequence.delivered, 3);
  EXPECT_EQ(movie.encoder, "png");
  for (const char* name : {"m_01.png", "m_02.png", "m_03.png"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir / "m_00.png"));
  EXPECT_FALSE(fs::exists(dir / "m_04.png"));
  // Rules: movies need an animation, image outputs take no frame range.
  try {
    (void)volren::render_file(r, scene, dir / "x.png", o);
    ADD_FAILURE() << "a frame range was accepted for an image";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "frames");
  }
  Scene still = scene;
  still.animation.reset();
  try {
    (void)volren::render_file(r, still, dir / "s_%d.png", {});
    ADD_FAILURE() << "a movie of a still scene was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "output");
  }
  try {
    (void)volren::render_file(r, scene, dir / "x.tiff", {});
    ADD_FAILURE() << "a .tiff output was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.argument(), "output");
  }
}

TEST(Frames, CancelledMp4KeepsTheFramesDeliveredAndAnEmptyOneKeepsTheOldFile) {
  if (!volren::MovieWriter::mp4_supported()) GTEST_SKIP() << "no MP4 support in this build";
  ScratchDir dir;
  Renderer r = cpu();
  const Scene scene = fade_scene(1.0, 0.2, R"({"normalize": "image", "png_frames": [1, 4]})");
  volren::RenderFileOptions o;
  int done = 0;
  o.sequence.progress = [&](const volren::SequenceProgress& p) { done = p.done; };
  o.sequence.cancelled = [&] { return done >= 2; };
  const auto rep = volren::render_file(r, scene, dir / "m.mp4", o);
  EXPECT_TRUE(rep.sequence.cancelled);
  EXPECT_EQ(rep.sequence.delivered, 2);
  EXPECT_TRUE(fs::exists(dir / "m.mp4"));
  EXPECT_GT(fs::file_size(dir / "m.mp4"), 0u);
  EXPECT_TRUE(fs::exists(dir / "m_0001.png"));   // a side PNG of a frame delivered
  EXPECT_FALSE(fs::exists(dir / "m_0004.png"));  // and none of one never rendered
  EXPECT_EQ(rep.written, (std::vector<fs::path>{dir / "m.mp4", dir / "m_0001.png"}));
  // Cancelled before the first frame: no movie, and the old file stays.
  const fs::path old = dir.write("old.mp4", "old");
  o.sequence.cancelled = [] { return true; };
  EXPECT_EQ(volren::render_file(r, scene, old, o).sequence.delivered, 0);
  EXPECT_EQ(ScratchDir::read(old), "old");
}

}  // namespace
