// Movies: MP4s written by MovieWriter are decoded back through libavformat/libavcodec (frame
// count, size, frame rate, colour and orientation), PNG sequences through libpng, and the
// `volren render` command writes movies of animated scenes (sequence normalization checked on a
// fade whose frame maxima are known in closed form).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/png_read.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/movie.hpp"

#if defined(VOLREN_HAVE_LIBAV)
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}
#endif

namespace {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;
using volren::Image;
using volren::MovieWriter;
using volren::test::read_png;
using volren::test::Rgb8;
using volren::test::ScratchDir;

Image flat(int w, int h, float r, float g, float b) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = img.pixel(x, y);
      p[0] = r;
      p[1] = g;
      p[2] = b;
      p[3] = 1.0f;
    }
  }
  return img;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(MovieWriterPattern, PatternsAndNumbering) {
  EXPECT_TRUE(MovieWriter::is_sequence_pattern("out/frames_%04d.png"));
  EXPECT_TRUE(MovieWriter::is_sequence_pattern("f%d.png"));
  EXPECT_FALSE(MovieWriter::is_sequence_pattern("frames.png"));
  EXPECT_FALSE(MovieWriter::is_sequence_pattern("f_%04x.png"));
  EXPECT_FALSE(MovieWriter::is_sequence_pattern("f_%d_%d.png"));
  EXPECT_FALSE(MovieWriter::is_sequence_pattern("100%.png"));
  EXPECT_EQ(MovieWriter::sequence_path("out/frames_%04d.png", 12), fs::path("out/frames_0012.png"));
  EXPECT_EQ(MovieWriter::sequence_path("f%d.png", 12345), fs::path("f12345.png"));
  EXPECT_EQ(MovieWriter::sequence_path("f%02d.png", 123), fs::path("f123.png"));
  EXPECT_THROW(MovieWriter::sequence_path("f.png", 1), Error);
}

TEST(MovieWriterPng, NumberedFramesHoldTheClampedValues) {
  ScratchDir dir;
  volren::MovieOptions options;
  options.first_number = 7;
  MovieWriter movie(dir / "frames_%03d.png", 5, 3, options);
  EXPECT_EQ(movie.encoder(), "png");
  Image a = flat(5, 3, 0.5f, 1.5f, -0.25f);  // no normalization: 128, clamped 255 and 0
  a.pixel(4, 2)[0] = 0.2f;
  movie.add_frame(a);
  movie.add_frame(flat(5, 3, 0.0f, 0.25f, 1.0f));
  movie.close();
  EXPECT_EQ(movie.frames_written(), 2);
  ASSERT_TRUE(fs::exists(dir / "frames_007.png"));
  ASSERT_TRUE(fs::exists(dir / "frames_008.png"));
  EXPECT_FALSE(fs::exists(dir / "frames_009.png"));
  const Rgb8 p = read_png(dir / "frames_007.png");
  ASSERT_EQ(p.width, 5);
  ASSERT_EQ(p.height, 3);
  EXPECT_EQ(p.at(0, 0)[0], 128);
  EXPECT_EQ(p.at(0, 0)[1], 255);
  EXPECT_EQ(p.at(0, 0)[2], 0);
  EXPECT_EQ(p.at(4, 2)[0], 51);
  const Rgb8 q = read_png(dir / "frames_008.png");
  EXPECT_EQ(q.at(2, 1)[1], 64);
}

TEST(MovieWriterErrors, BadArgumentsAndPaths) {
  ScratchDir dir;
  const auto category = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return e.category();
    }
    return ErrorCategory::internal;
  };
  EXPECT_EQ(category([&] { MovieWriter m(dir / "a.avi", 4, 4); }), ErrorCategory::invalid_argument);
  EXPECT_EQ(category([&] { MovieWriter m(dir / "a_%04d.jpg", 4, 4); }),
            ErrorCategory::invalid_argument);
  EXPECT_EQ(category([&] { MovieWriter m(dir / "a_%s.png", 4, 4); }),
            ErrorCategory::invalid_argument);
  EXPECT_EQ(category([&] { MovieWriter m(dir / "a.mp4", 0, 4); }), ErrorCategory::invalid_argument);
  EXPECT_EQ(category([&] { MovieWriter m(dir / "a.mp4", 4, 4, 0.0); }),
            ErrorCategory::invalid_argument);
  try {
    MovieWriter m(dir / "missing" / "a_%04d.png", 4, 4);
    ADD_FAILURE() << "no error for a missing directory";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::io);
    EXPECT_EQ(e.argument(), (dir / "missing" / "a_%04d.png").string());
  }
  MovieWriter seq(dir / "s_%d.png", 4, 4);
  EXPECT_EQ(category([&] { seq.add_frame(flat(5, 4, 0, 0, 0)); }), ErrorCategory::invalid_argument);
  seq.close();
  EXPECT_EQ(category([&] { seq.add_frame(flat(4, 4, 0, 0, 0)); }), ErrorCategory::io);
}

#if defined(VOLREN_HAVE_LIBAV)

/// The 8-bit code of a colour value (what an encoder is given).
int level(float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

struct Decoded {
  int frames = 0;
  int width = 0;
  int height = 0;
  double fps = 0.0;
  std::string codec;
  std::vector<Rgb8> images;
};

// Demux and decode every frame; yuv420p -> RGB by the inverse of the matrix and range the
// stream is tagged with (BT.709 or BT.601), evaluated here in double rather than by swscale.
Decoded decode(const fs::path& path) {
  Decoded out;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.string().c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << path;
    return out;
  }
  EXPECT_GE(avformat_find_stream_info(format, nullptr), 0);
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (index < 0 || decoder == nullptr) {
    ADD_FAILURE() << "no video stream in " << path;
    avformat_close_input(&format);
    return out;
  }
  AVStream* stream = format->streams[index];
  out.fps = av_q2d(stream->avg_frame_rate);
  out.codec = decoder->name;
  AVCodecContext* ctx = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(ctx, stream->codecpar);
  EXPECT_GE(avcodec_open2(ctx, decoder, nullptr), 0);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  const auto drain = [&] {
    while (avcodec_receive_frame(ctx, frame) == 0) {
      ++out.frames;
      out.width = frame->width;
      out.height = frame->height;
      EXPECT_EQ(frame->format, AV_PIX_FMT_YUV420P);
      const bool bt709 = frame->colorspace == AVCOL_SPC_BT709;
      const double kr = bt709 ? 0.2126 : 0.299;
      const double kb = bt709 ? 0.0722 : 0.114;
      const bool full = frame->color_range == AVCOL_RANGE_JPEG;
      Rgb8 img;
      img.width = frame->width;
      img.height = frame->height;
      img.data.resize(static_cast<std::size_t>(img.width) * img.height * 3);
      for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
          const double luma = frame->data[0][y * frame->linesize[0] + x];
          const double cb = frame->data[1][(y / 2) * frame->linesize[1] + x / 2];
          const double cr = frame->data[2][(y / 2) * frame->linesize[2] + x / 2];
          const double yy = full ? luma / 255.0 : (luma - 16.0) / 219.0;
          const double pb = full ? (cb - 128.0) / 255.0 : (cb - 128.0) / 224.0;
          const double pr = full ? (cr - 128.0) / 255.0 : (cr - 128.0) / 224.0;
          const double r = yy + 2.0 * (1.0 - kr) * pr;
          const double b = yy + 2.0 * (1.0 - kb) * pb;
          const double g = (yy - kr * r - kb * b) / (1.0 - kr - kb);
          std::uint8_t* p = img.data.data() + (static_cast<std::size_t>(y) * img.width + x) * 3;
          p[0] = static_cast<std::uint8_t>(std::lround(std::clamp(r, 0.0, 1.0) * 255.0));
          p[1] = static_cast<std::uint8_t>(std::lround(std::clamp(g, 0.0, 1.0) * 255.0));
          p[2] = static_cast<std::uint8_t>(std::lround(std::clamp(b, 0.0, 1.0) * 255.0));
        }
      }
      out.images.push_back(std::move(img));
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) {
      EXPECT_GE(avcodec_send_packet(ctx, packet), 0);
      drain();
    }
    av_packet_unref(packet);
  }
  avcodec_send_packet(ctx, nullptr);
  drain();
  av_frame_free(&frame);
  av_packet_free(&packet);
  avcodec_free_context(&ctx);
  avformat_close_input(&format);
  return out;
}

TEST(MovieWriterMp4, DecodesToTheFramesColoursAndRateWritten) {
  ScratchDir dir;
  const fs::path target = dir / "grey.mp4";
  constexpr int kFrames = 12;
  {
    MovieWriter movie(target, 64, 48, 24.0);
    EXPECT_NE(movie.encoder().find("264"), std::string::npos) << movie.encoder();
    EXPECT_EQ(movie.encoded_width(), 64);
    for (int k = 0; k < kFrames; ++k) {
      const float g = 0.1f + 0.07f * static_cast<float>(k);
      movie.add_frame(flat(64, 48, g, 0.9f - 0.5f * g, 0.35f));
      // Until close() only the temporary exists.
      EXPECT_FALSE(fs::exists(target));
    }
    const std::vector<std::string> names = listing(dir.path());
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0].rfind("grey.mp4.tmp-" + std::to_string(::getpid()) + ".", 0), 0u)
        << names[0];
    movie.close();
    EXPECT_EQ(movie.frames_written(), kFrames);
  }
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"grey.mp4"});

  const Decoded d = decode(target);
  EXPECT_EQ(d.codec, "h264");
  EXPECT_EQ(d.frames, kFrames);
  EXPECT_EQ(d.width, 64);
  EXPECT_EQ(d.height, 48);
  EXPECT_DOUBLE_EQ(d.fps, 24.0);
  ASSERT_EQ(d.images.size(), static_cast<std::size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) {
    const float g = 0.1f + 0.07f * static_cast<float>(k);
    EXPECT_NEAR(d.images[k].mean(0), level(g), 3.0) << "frame " << k;
    EXPECT_NEAR(d.images[k].mean(1), level(0.9f - 0.5f * g), 3.0) << "frame " << k;
    EXPECT_NEAR(d.images[k].mean(2), level(0.35f), 3.0) << "frame " << k;
  }
}

TEST(MovieWriterMp4, OddSizeIsPaddedAndNotMirrored) {
  ScratchDir dir;
  const fs::path target = dir / "odd.mp4";
  // Left half red, right half blue; top rows green added: checks orientation both ways.
  Image img(33, 21);
  for (int y = 0; y < 21; ++y) {
    for (int x = 0; x < 33; ++x) {
      float* p = img.pixel(x, y);
      p[0] = x < 16 ? 0.9f : 0.1f;
      p[1] = y < 10 ? 0.8f : 0.1f;
      p[2] = x < 16 ? 0.1f : 0.9f;
    }
  }
  MovieWriter movie(target, 33, 21, 10.0);
  EXPECT_EQ(movie.encoded_width(), 34);
  EXPECT_EQ(movie.encoded_height(), 22);
  for (int k = 0; k < 3; ++k) movie.add_frame(img);
  movie.close();
  const Decoded d = decode(target);
  ASSERT_EQ(d.frames, 3);
  EXPECT_EQ(d.width, 34);
  EXPECT_EQ(d.height, 22);
  EXPECT_DOUBLE_EQ(d.fps, 10.0);
  const Rgb8& f = d.images[1];
  const auto near = [](const std::uint8_t* p, int r, int g, int b) {
    return std::abs(p[0] - r) <= 12 && std::abs(p[1] - g) <= 12 && std::abs(p[2] - b) <= 12;
  };
  EXPECT_TRUE(near(f.at(4, 3), 230, 204, 26));   // top left: red + green
  EXPECT_TRUE(near(f.at(28, 3), 26, 204, 230));  // top right: blue + green
  EXPECT_TRUE(near(f.at(4, 17), 230, 26, 26));   // bottom left: red
  EXPECT_TRUE(near(f.at(28, 17), 26, 26, 230));  // bottom right: blue
  EXPECT_TRUE(near(f.at(33, 21), 26, 26, 230));  // padding repeats the last column and row
}

TEST(MovieWriterMp4, UnclosedOrEmptyMovieLeavesNothing) {
  ScratchDir dir;
  {
    MovieWriter movie(dir / "a.mp4", 16, 16);
    movie.add_frame(flat(16, 16, 0.5f, 0.5f, 0.5f));
  }  // destroyed without close()
  EXPECT_TRUE(listing(dir.path()).empty());
  MovieWriter empty(dir / "b.mp4", 16, 16);
  try {
    empty.close();
    ADD_FAILURE() << "an empty movie was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::io);
    EXPECT_EQ(e.argument(), (dir / "b.mp4").string());
  }
  EXPECT_TRUE(listing(dir.path()).empty());
  // An existing file survives a failed movie.
  const fs::path keep = dir.write("c.mp4", "old");
  {
    MovieWriter movie(keep, 16, 16);
    movie.add_frame(flat(16, 16, 0.5f, 0.5f, 0.5f));
  }
  EXPECT_EQ(ScratchDir::read(keep), "old");
}

// Two writers of one path at once (two movies started in one MATLAB session): each encodes
// into a temporary of its own, each close() succeeds, and the file is the movie closed last,
// frame for frame.
TEST(MovieWriterMp4, TwoWritersOfOnePathEachCommitTheirOwnFrames) {
  ScratchDir dir;
  const fs::path target = dir / "same.mp4";
  MovieWriter a(target, 32, 16, 24.0);
  MovieWriter b(target, 32, 16, 24.0);
  for (int k = 0; k < 5; ++k) {
    if (k < 2) a.add_frame(flat(32, 16, 0.9f, 0.1f, 0.1f));
    b.add_frame(flat(32, 16, 0.1f, 0.1f, 0.9f));
  }
  a.close();
  EXPECT_EQ(decode(target).frames, 2);
  b.close();
  const Decoded d = decode(target);
  EXPECT_EQ(d.frames, 5);
  ASSERT_EQ(d.images.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(d.images[k].mean(2), level(0.9f), 3.0) << k;
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"same.mp4"});
}

#endif  // VOLREN_HAVE_LIBAV

// --- volren render with animated scenes ---

#if defined(VOLREN_CLI_PATH)

using volren::test::CliRun;
using volren::test::run_cli;
using volren::test::shell_quote;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A constant cube seen head on, emission factor keyed 1 -> 0.2 over frames 0..4 with nothing
// else changing: every pixel of frame k is f_k times frame 0's, f_k = 1 - 0.2k. Normalized as a
// sequence, frame k's brightest level is round(255 f_k); normalized per image it is 255.
std::string fade_scene(const std::string& output) {
  return R"({"image": {"width": 64, "height": 48}, "backend": "cpu",
    "volumes": {"v": {"constant": 1.0}},
    "passes": [{"emission": "v", "absorption": "v", "color": [1, 0.5, 0.25]}],
    "animation": {"frames": 5, "fps": 12, "keyframes": [
      {"frame": 0, "passes": [{"factors": {"emission": 1.0}}]},
      {"frame": 4, "passes": [{"factors": {"emission": 0.2}}]}]},
    "output": )" +
         output + "}";
}

TEST(CliMovie, PngSequenceIsNormalizedOverTheSequence) {
  ScratchDir dir;
  const fs::path scene = dir.write("fade.json", fade_scene(R"({"normalize": "sequence"})"));
  const CliRun r = run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                    shell_quote((dir / "f_%02d.png").string()) + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(contains(r.err, "\r")) << "progress bar on a non-terminal: " << r.err;
  for (int k = 0; k < 5; ++k) {
    const Rgb8 p = read_png(dir / ("f_0" + std::to_string(k) + ".png"));
    ASSERT_EQ(p.width, 64);
    EXPECT_NEAR(p.max(), 255.0 * (1.0 - 0.2 * k), 1.0) << "frame " << k;
  }
  EXPECT_FALSE(fs::exists(dir / "f_05.png"));

  // With too little memory for five frames the range comes from a first pass: same pictures.
  const CliRun twice =
      run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                       shell_quote((dir / "t_%02d.png").string()) + " --max-memory 200K --verbose");
  ASSERT_EQ(twice.exit_code, 0) << twice.err;
  EXPECT_TRUE(contains(twice.err, "rendered twice")) << twice.err;
  for (const char* k : {"00", "02", "04"}) {
    EXPECT_EQ(ScratchDir::read(dir / ("t_" + std::string(k) + ".png")),
              ScratchDir::read(dir / ("f_" + std::string(k) + ".png")))
        << k;
  }

  // Per-image normalization makes every frame full brightness; --frames picks 1..2 only.
  const fs::path per_image = dir.write("img.json", fade_scene(R"({"normalize": "image"})"));
  const CliRun s = run_cli(dir, "render " + shell_quote(per_image.string()) + " -o " +
                                    shell_quote((dir / "g_%d.png").string()) + " --frames 1:3 -q");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_FALSE(contains(s.err, "note")) << s.err;  // --quiet; warnings still come
  EXPECT_FALSE(fs::exists(dir / "g_0.png"));
  EXPECT_EQ(read_png(dir / "g_1.png").max(), 255);
  EXPECT_EQ(read_png(dir / "g_2.png").max(), 255);
  EXPECT_FALSE(fs::exists(dir / "g_3.png"));
}

#if defined(VOLREN_HAVE_LIBAV)
TEST(CliMovie, Mp4WithComplementAndPngFrames) {
  ScratchDir dir;
  const fs::path scene = dir.write(
      "fade.json",
      fade_scene(R"({"normalize": "sequence", "complement": true, "png_frames": [0, 3]})"));
  const fs::path out = dir / "fade.mp4";
  const CliRun r = run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                    shell_quote(out.string()) + " --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "encoder")) << r.err;
  const Decoded d = decode(out);
  EXPECT_EQ(d.frames, 5);
  EXPECT_EQ(d.width, 64);
  EXPECT_EQ(d.height, 48);
  EXPECT_DOUBLE_EQ(d.fps, 12.0);
  // Complemented: the background is white and the cube's red channel is darkest in frame 0.
  ASSERT_EQ(d.images.size(), 5u);
  EXPECT_NEAR(d.images[0].at(0, 0)[0], 255, 4);
  EXPECT_NEAR(d.images[0].at(32, 24)[0], 0, 6);
  EXPECT_NEAR(d.images[4].at(32, 24)[0], 255 * 0.8, 6);
  // png_frames: the same frames, losslessly, next to the movie.
  const Rgb8 p0 = read_png(dir / "fade_0000.png");
  const Rgb8 p3 = read_png(dir / "fade_0003.png");
  EXPECT_EQ(p0.at(32, 24)[0], 0);
  EXPECT_NEAR(p3.at(32, 24)[0], 255 * 0.6, 1.0);
  EXPECT_FALSE(fs::exists(dir / "fade_0001.png"));

  // A still of one frame of an animated scene.
  const CliRun still = run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                        shell_quote((dir / "still.png").string()) + " --frame 2");
  ASSERT_EQ(still.exit_code, 0) << still.err;
  EXPECT_TRUE(contains(still.err, "note")) << still.err;  // normalized by itself
  EXPECT_EQ(read_png(dir / "still.png").at(32, 24)[0], 0);
}
#endif

TEST(CliMovie, ErrorsAndVariants) {
  ScratchDir dir;
  const fs::path still = dir.write("still.json", R"({"image": {"width": 8, "height": 6},
    "backend": "cpu", "volumes": {"v": {"constant": 1}},
    "passes": [{"emission": "v", "absorption": "v"}],
    "stereo": {"mode": "side_by_side", "x_offset": 0.5},
    "variants": {"small": {"image": {"width": 4}}}})");
  const CliRun movie = run_cli(dir, "render " + shell_quote(still.string()) + " -o " +
                                        shell_quote((dir / "m_%d.png").string()));
  EXPECT_EQ(movie.exit_code, 2);
  EXPECT_TRUE(contains(movie.err, "animation")) << movie.err;
  EXPECT_FALSE(fs::exists(dir / "m_0.png"));

  const CliRun frames = run_cli(dir, "render " + shell_quote(still.string()) + " -o " +
                                         shell_quote((dir / "x.png").string()) + " --frames 0:2");
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_TRUE(contains(frames.err, "--frames")) << frames.err;

  // Side by side doubles the width; the variant patch sets the eye width to 4.
  ASSERT_EQ(run_cli(dir, "render " + shell_quote(still.string()) + " -o " +
                             shell_quote((dir / "sbs.png").string()))
                .exit_code,
            0);
  EXPECT_EQ(read_png(dir / "sbs.png").width, 16);
  const CliRun small =
      run_cli(dir, "render " + shell_quote(still.string()) + " -o " +
                       shell_quote((dir / "small.png").string()) + " --variant small");
  ASSERT_EQ(small.exit_code, 0) << small.err;
  EXPECT_EQ(read_png(dir / "small.png").width, 8);
  const CliRun nope = run_cli(dir, "render " + shell_quote(still.string()) + " -o " +
                                       shell_quote((dir / "n.png").string()) + " --variant big");
  EXPECT_EQ(nope.exit_code, 2);
  EXPECT_TRUE(contains(nope.err, "--variant: the scene has no variant \"big\" (it has: small)"))
      << nope.err;

  const fs::path anim = dir.write("a.json", fade_scene("{}"));
  const CliRun range = run_cli(dir, "render " + shell_quote(anim.string()) + " -o " +
                                        shell_quote((dir / "r_%d.png").string()) + " --frames 3:9");
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_TRUE(contains(range.err, "--frames")) << range.err;
  const CliRun pattern = run_cli(dir, "render " + shell_quote(anim.string()) + " -o " +
                                          shell_quote((dir / "r_%d.jpg").string()));
  EXPECT_EQ(pattern.exit_code, 2);
  EXPECT_EQ(listing(dir.path()),
            (std::vector<std::string>{"a.json", "sbs.png", "small.png", "still.json"}));
}

#endif  // VOLREN_CLI_PATH

}  // namespace
