// The `volren` command-line tool end to end: it is run as a separate process, as a user would.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/cli_run.hpp"
#include "support/scratch_dir.hpp"
#include "volren/image.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using volren::test::ScratchDir;

#if defined(VOLREN_CLI_PATH)

using volren::test::CliRun;
using volren::test::run_cli;
using volren::test::shell_quote;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

fs::path example(const char* name) {
  return fs::path(VOLREN_SOURCE_DIR) / "examples" / "scenes" / name;
}

TEST(CliRender, ConstantCubeToNpyMatchesClosedForm) {
  ScratchDir dir;
  const fs::path out = dir / "cube.npy";
  const CliRun r =
      run_cli(dir, "render " + shell_quote(example("constant_cube.json").string()) + " -o " +
                       shell_quote(out.string()) + " --backend cpu --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // No lights and no illumination table: the renderer warns, the CLI passes it on.
  EXPECT_TRUE(contains(r.err, "volren: warning: ")) << r.err;

  const volren::Image img = volren::read_npy(out);
  ASSERT_EQ(img.width, 33);
  ASSERT_EQ(img.height, 21);
  bool nonzero = false;
  for (float v : img.rgba) {
    ASSERT_TRUE(std::isfinite(v));
    nonzero = nonzero || v != 0.0f;
  }
  EXPECT_TRUE(nonzero);
  // Corners: rays with |u| = 1 at focal length 3 pass beside the box [-1, 1]^3 at distance 6.
  for (float v : {img.pixel(0, 0)[3], img.pixel(32, 20)[3]}) EXPECT_EQ(v, 0.0f);

  // The centre pixel (16, 10) looks straight down +z: t0 = 5, t1 = 7. For 1x1x1 dims the
  // default step is 1/(2.2*sqrt(2)), so samples k = 0..6 (6*step <= 2 < 7*step). Constant E = 2,
  // A = 1, C = (1, 0.5, 0.25) and no reflected light give
  //   alpha = 1 - exp(-A*step), S_a = 1 - (1 - alpha)^7, S_rgb = C * E * step * S_a.
  const double step = 1.0 / (2.2 * std::sqrt(2.0));
  const double alpha = 1.0 - std::exp(-1.0 * step);
  const double s_a = 1.0 - std::pow(1.0 - alpha, 7);
  const double color[3] = {1.0, 0.5, 0.25};
  const float* centre = img.pixel(16, 10);
  EXPECT_NEAR(centre[3], s_a, 1e-4 * s_a);
  for (int c = 0; c < 3; ++c) {
    const double expected = color[c] * 2.0 * step * s_a;
    EXPECT_NEAR(centre[c], expected, 1e-4 * expected) << "channel " << c;
  }
}

TEST(CliRender, PngOutputAndVerbose) {
  ScratchDir dir;
  const fs::path out = dir / "cube.png";
  const CliRun r = run_cli(dir, "render " + shell_quote(example("constant_cube.json").string()) +
                                    " -o " + shell_quote(out.string()) +
                                    " --backend cpu --width 20 --height 10 --verbose");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "cpu")) << r.err;
  EXPECT_TRUE(contains(r.err, "20x10")) << r.err;
  EXPECT_TRUE(contains(r.err, "render time")) << r.err;
  const std::string png = ScratchDir::read(out);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // IHDR width and height, big endian, at bytes 16..23.
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), 20u);
  EXPECT_EQ(be32(20), 10u);
}

TEST(CliHelp, ListsOptions) {
  ScratchDir dir;
  const CliRun r = run_cli(dir, "render --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* opt : {"--backend", "--threads", "--device", "-o", "--output", "--width",
                          "--height", "--verbose"}) {
    EXPECT_TRUE(contains(r.out, opt)) << opt << " missing from:\n" << r.out;
  }
  const CliRun p = run_cli(dir, "phantom --help");
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_TRUE(contains(p.out, "--size")) << p.out;
  EXPECT_TRUE(contains(p.out, "--seed")) << p.out;
  const CliRun top = run_cli(dir, "--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_TRUE(contains(top.out, "render") && contains(top.out, "phantom")) << top.out;
  const CliRun v = run_cli(dir, "--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_TRUE(contains(v.out, "volren ")) << v.out;
}

TEST(CliErrors, BadSceneExitsTwoWithKeyPath) {
  ScratchDir dir;
  const fs::path scene = dir.write("bad.json", R"({"image": {"width": 4, "height": 4},
    "volumes": {"v": {"constant": 1}},
    "passes": [{"emission": "v", "absorption": "v", "factors": {"emission": "lots"}}]})");
  const CliRun r = run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                    shell_quote((dir / "x.npy").string()) + " --backend cpu");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "volren: error: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "passes[0].factors.emission")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "x.npy"));

  const CliRun missing = run_cli(dir, "render " + shell_quote((dir / "nope.json").string()) +
                                          " -o " + shell_quote((dir / "x.npy").string()));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "nope.json")) << missing.err;
}

TEST(CliErrors, UnknownOutputExtensionAndUsage) {
  ScratchDir dir;
  const CliRun r = run_cli(dir, "render " + shell_quote(example("constant_cube.json").string()) +
                                    " -o " + shell_quote((dir / "out.tiff").string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, ".tiff")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.tiff"));

  EXPECT_EQ(run_cli(dir, "render").exit_code, 2);  // missing scene and -o
  EXPECT_EQ(run_cli(dir, "frobnicate").exit_code, 2);
  const CliRun threads =
      run_cli(dir, "render " + shell_quote(example("constant_cube.json").string()) +
                       " -o x.npy --threads -3");
  EXPECT_EQ(threads.exit_code, 2);
  EXPECT_TRUE(contains(threads.err, "volren: error: ")) << threads.err;
}

TEST(CliPhantom, WritesVolumesAndARenderableScene) {
  ScratchDir dir;
  const fs::path prefix = dir / "ph";
  const CliRun r = run_cli(dir, "phantom " + shell_quote(prefix.string()) + " --size 40 25 25");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::uintmax_t bytes = 40u * 25u * 25u * 4u;  // float32
  EXPECT_EQ(fs::file_size(dir / "ph_anatomy.raw"), bytes);
  EXPECT_EQ(fs::file_size(dir / "ph_expression.raw"), bytes);
  ASSERT_TRUE(fs::exists(dir / "ph.json"));

  const volren::Scene s = volren::load_scene(dir / "ph.json");
  EXPECT_EQ(s.width, 40);  // 800 x 500 scaled by 40 / 800
  EXPECT_EQ(s.height, 25);
  EXPECT_FLOAT_EQ(s.camera.focal_length, 3.0f);
  EXPECT_FLOAT_EQ(s.camera.distance, 6.0f);
  volren::Camera expected;
  expected.rotate(90, 0, 0).rotate(-15, 15, 15);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_FLOAT_EQ(s.camera.rotation.m[i][j], expected.rotation.m[i][j]);
  ASSERT_GE(s.passes.size(), 1u);
  const volren::Pass& p = s.passes[0];
  EXPECT_EQ(p.emission->dims(), (volren::Dims{40, 25, 25}));
  EXPECT_TRUE(p.emission->same_as(*p.absorption));
  EXPECT_TRUE(p.reflection.is_constant());
  EXPECT_FLOAT_EQ(p.reflection.at(0, 0, 0), 1.0f);
  ASSERT_TRUE(p.illumination.has_value());
  EXPECT_EQ(p.illumination->dims(), (volren::Dims{64, 64, 64}));
  ASSERT_EQ(p.lights.size(), 1u);
  EXPECT_EQ(p.lights[0].color, (volren::Vec3{1.0f, 1.0f, 1.0f}));
  EXPECT_FLOAT_EQ(p.opacity_threshold, 0.95f);

  const CliRun render = run_cli(dir, "render " + shell_quote((dir / "ph.json").string()) + " -o " +
                                         shell_quote((dir / "ph.npy").string()) + " --backend cpu");
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const volren::Image img = volren::read_npy(dir / "ph.npy");
  EXPECT_EQ(img.width, 40);
  EXPECT_EQ(img.height, 25);
  double sum = 0.0;
  for (float v : img.rgba) {
    ASSERT_TRUE(std::isfinite(v));
    sum += v;
  }
  EXPECT_GT(sum, 0.0);
}

// Tens of thousands of threads cannot all be created; the bound is checked before any is.
TEST(CliRender, ThreadsAboveTheBoundExitTwoNamingTheFlag) {
  ScratchDir dir;
  const fs::path out = dir / "cube.npy";
  const CliRun r =
      run_cli(dir, "render " + shell_quote(example("constant_cube.json").string()) + " -o " +
                       shell_quote(out.string()) + " --backend cpu --threads 100000");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--threads: must be in [0, ")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

#else

TEST(Cli, NotBuilt) { GTEST_SKIP() << "volren_cli is not part of this build"; }

#endif

}  // namespace
