// The command line's first use: `volren --version`, unknown subcommands, `render` without -o
// (the name derived from the scene's), --width/--height for a scene without "image", --frames on
// a scene without animation, the camera flags (--view, --azimuth/--elevation, --eye) checked
// against an independent ray-box test of every pixel, and the progress bar of a slow still on a
// pseudo-terminal (and never on a pipe).
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/cli_run.hpp"
#include "support/scratch_dir.hpp"
#include "volren/formats.hpp"
#include "volren/image.hpp"
#include "volren/io.hpp"
#include "volren/movie.hpp"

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

void write_file(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

/// `volren ARGS` run from `dir` as its working directory.
CliRun run_in(const ScratchDir& dir, const std::string& args) {
  const fs::path out = dir / "cli_stdout.txt";
  const fs::path err = dir / "cli_stderr.txt";
  const std::string cmd = "cd " + shell_quote(dir.path().string()) + " && " +
                          shell_quote(VOLREN_CLI_PATH) + " " + args + " >" +
                          shell_quote(out.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ScratchDir::read(out);
  r.err = ScratchDir::read(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

const char* const kStill = R"({
  "image": {"width": 12, "height": 8},
  "volumes": {"glow": {"constant": 2.0}, "fog": {"constant": 1.0}},
  "passes": [{"emission": "glow", "absorption": "fog"}]
})";

// --- --version and subcommands ---

TEST(CliVersion, NamesBackendsFormatsAndMovies) {
  ScratchDir dir;
  const CliRun r = run_cli(dir, "--version");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "volren 0.")) << r.out;
  EXPECT_TRUE(contains(r.out, "backends: cpu")) << r.out;
  std::string formats = "volume formats: raw";
  if (volren::have_hdf5()) formats += ", hdf5";
  if (volren::have_tiff()) formats += ", tiff";
  if (volren::have_nrrd()) formats += ", nrrd";
  if (volren::have_nifti()) formats += ", nifti";
  EXPECT_TRUE(contains(r.out, formats + "\n")) << r.out;
  EXPECT_TRUE(contains(r.out, volren::MovieWriter::mp4_supported()
                                  ? "movies: mp4, png sequences"
                                  : "movies: png sequences (no MP4"))
      << r.out;
#if defined(VOLREN_HAVE_CUDA)
  EXPECT_TRUE(contains(r.out, "backends: cpu, cuda (")) << r.out;
#else
  EXPECT_TRUE(contains(r.out, "backends: cpu (no CUDA backend in this build)")) << r.out;
#endif
}

TEST(CliUsage, UnknownSubcommandIsNamed) {
  ScratchDir dir;
  const CliRun r = run_cli(dir, "rendr scene.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "unknown subcommand 'rendr'")) << r.err;
  EXPECT_TRUE(contains(r.err, "render, phantom, info, lut")) << r.err;
  EXPECT_FALSE(contains(r.err, "A subcommand is required")) << r.err;
  const CliRun none = run_cli(dir, "");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(contains(none.err, "a subcommand is required (one of: render, phantom")) << none.err;
}

// --- render without -o ---

TEST(CliRender, DefaultOutputIsTheSceneNameInTheWorkingDirectory) {
  ScratchDir dir;
  fs::create_directory(dir / "scenes");
  write_file(dir / "scenes" / "glow.json", kStill);
  const CliRun r = run_in(dir, "render scenes/glow.json --backend cpu");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "volren: wrote glow.png")) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "glow.png"));
  EXPECT_FALSE(fs::exists(dir / "scenes" / "glow.png"));
  // --quiet writes the same file without saying so.
  fs::remove(dir / "glow.png");
  const CliRun q = run_in(dir, "render scenes/glow.json --backend cpu -q");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  EXPECT_FALSE(contains(q.err, "wrote")) << q.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "glow.png"));
}

TEST(CliRender, DefaultOutputOfAnAnimatedSceneIsAMovie) {
  ScratchDir dir;
  write_file(dir / "turn.json", R"({
    "image": {"width": 8, "height": 6},
    "volumes": {"glow": {"constant": 2.0}, "fog": {"constant": 1.0}},
    "passes": [{"emission": "glow", "absorption": "fog"}],
    "animation": {"frames": 2, "rotate_per_frame": [0, 10, 0]}
  })");
  const CliRun r = run_in(dir, "render turn.json --backend cpu");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  if (volren::MovieWriter::mp4_supported()) {
    EXPECT_TRUE(contains(r.err, "volren: wrote turn.mp4")) << r.err;
    EXPECT_GT(fs::file_size(dir / "turn.mp4"), 0u);
  } else {
    EXPECT_TRUE(contains(r.err, "volren: wrote turn_%04d.png")) << r.err;
    EXPECT_TRUE(fs::is_regular_file(dir / "turn_0000.png"));
    EXPECT_TRUE(fs::is_regular_file(dir / "turn_0001.png"));
  }
}

// --- --width/--height and "image" ---

TEST(CliRender, WidthAndHeightSufficeWithoutImage) {
  ScratchDir dir;
  write_file(dir / "sizeless.json", R"({
    "volumes": {"glow": {"constant": 2.0}, "fog": {"constant": 1.0}},
    "passes": [{"emission": "glow", "absorption": "fog"}]
  })");
  const fs::path out = dir / "s.npy";
  const std::string scene = shell_quote((dir / "sizeless.json").string());
  const CliRun r = run_cli(dir, "render " + scene + " -o " + shell_quote(out.string()) +
                                    " --backend cpu --width 14 --height 9");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const volren::Image img = volren::read_npy(out);
  EXPECT_EQ(img.width, 14);
  EXPECT_EQ(img.height, 9);
  // Centre of an odd-sized image: the ray along +z through the unit cube, 7 samples (as in
  // CliRender.ConstantCubeToNpyMatchesClosedForm): S_a = 1 - exp(-step)^7.
  const double step = 1.0 / (2.2 * std::sqrt(2.0));
  EXPECT_NEAR(img.pixel(7, 4)[3], 1.0 - std::exp(-7.0 * step), 1e-5);

  const CliRun neither = run_cli(dir, "render " + scene + " -o " + shell_quote(out.string()));
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_TRUE(contains(neither.err,
                       "--width: the scene has no \"image\" size; give --width and "
                       "--height"))
      << neither.err;
  const CliRun width_only =
      run_cli(dir, "render " + scene + " -o " + shell_quote(out.string()) + " --width 5");
  EXPECT_EQ(width_only.exit_code, 2);
  EXPECT_TRUE(contains(width_only.err, "--height: the scene has no \"image\" size"))
      << width_only.err;
}

// --- --frames ---

TEST(CliRender, FramesOnASceneWithoutAnimationSaysSo) {
  ScratchDir dir;
  write_file(dir / "still.json", kStill);
  const std::string scene = shell_quote((dir / "still.json").string());
  std::vector<std::string> outs = {"a.png", "a_%04d.png"};
  if (volren::MovieWriter::mp4_supported()) outs.push_back("a.mp4");
  for (const std::string& out : outs) {
    const CliRun r = run_cli(
        dir, "render " + scene + " -o " + shell_quote((dir / out).string()) + " --frames 0:2");
    EXPECT_EQ(r.exit_code, 2) << out;
    EXPECT_TRUE(contains(r.err, "--frames: the scene has no \"animation\"")) << r.err;
    EXPECT_FALSE(contains(r.err, "--frame N")) << r.err;  // which would fail the same way
  }
  // An animated scene with an image output: --frame N is what picks its frame.
  write_file(dir / "anim.json", R"({
    "image": {"width": 4, "height": 4},
    "volumes": {"c": {"constant": 1.0}},
    "passes": [{"emission": "c", "absorption": "c"}],
    "animation": {"frames": 3}
  })");
  const CliRun r = run_cli(dir, "render " + shell_quote((dir / "anim.json").string()) + " -o " +
                                    shell_quote((dir / "b.png").string()) + " --frames 1:2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--frames: selects frames of a movie output")) << r.err;
  EXPECT_TRUE(contains(r.err, "use --frame N")) << r.err;
  const CliRun frame =
      run_cli(dir, "render " + shell_quote((dir / "anim.json").string()) + " -o " +
                       shell_quote((dir / "b.png").string()) + " --frame 1 --backend cpu");
  EXPECT_EQ(frame.exit_code, 0) << frame.err;
}

// --- Camera flags ---

using V3 = std::array<double, 3>;

/// Whether the ray of pixel (px, py) meets the box [-b, b] (SPEC §3, slab method, double).
bool ray_hits_box(const V3& x, const V3& y, const V3& z, double d, double f, int w, int h, int px,
                  int py, const V3& b) {
  const double u = 2.0 * (px + 0.5) / w - 1.0;
  const double v = (2.0 * (py + 0.5) / h - 1.0) * h / w;
  double t0 = 0.0, t1 = 1e30;
  for (int a = 0; a < 3; ++a) {
    const double o = -d * z[a];
    const double dir = u * x[a] + v * y[a] + f * z[a];
    if (std::abs(dir) < 1e-15) {
      if (std::abs(o) > b[a]) return false;
      continue;
    }
    double ta = (-b[a] - o) / dir, tb = (b[a] - o) / dir;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

TEST(CliRender, CameraFlagsShowTheBoxFromTheirSide) {
  ScratchDir dir;
  // A constant 1x1x1 volume with element size (1, 0.5, 0.25): the box is (1, 0.5, 0.25).
  write_file(dir / "slab.json", R"({
    "image": {"width": 40, "height": 30},
    "camera": {"rotate": [[10, 20, 30]]},
    "volumes": {"glow": {"constant": 2.0}, "fog": {"constant": 1.0}},
    "passes": [{"emission": "glow", "absorption": "fog", "element_size": [1, 0.5, 0.25]}]
  })");
  const V3 b{1.0, 0.5, 0.25};
  struct Case {
    std::string flags;
    V3 x, y, z;
    double d;
  };
  const Case cases[] = {
      {"--view front", {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, 6},
      {"--view left", {0, 0, -1}, {0, 1, 0}, {1, 0, 0}, 6},
      {"--azimuth 90", {0, 0, 1}, {0, 1, 0}, {-1, 0, 0}, 6},
      {"--elevation 90 --distance 4", {1, 0, 0}, {0, 0, -1}, {0, 1, 0}, 4},
      {"--eye 0 -5 0 --up 0 0 1", {1, 0, 0}, {0, 0, -1}, {0, 1, 0}, 5},
      {"--eye 0 0 7", {-1, 0, 0}, {0, 1, 0}, {0, 0, -1}, 7},
  };
  std::vector<std::vector<bool>> masks;
  for (const Case& c : cases) {
    const fs::path out = dir / "view.npy";
    const CliRun r = run_cli(dir, "render " + shell_quote((dir / "slab.json").string()) + " -o " +
                                      shell_quote(out.string()) + " --backend cpu " + c.flags);
    ASSERT_EQ(r.exit_code, 0) << c.flags << ": " << r.err;
    const volren::Image img = volren::read_npy(out);
    int mismatches = 0, hits = 0;
    std::vector<bool> mask;
    for (int py = 0; py < img.height; ++py) {
      for (int px = 0; px < img.width; ++px) {
        const bool expected =
            ray_hits_box(c.x, c.y, c.z, c.d, 3.0, img.width, img.height, px, py, b);
        const bool got = img.pixel(px, py)[3] > 0.0f;
        mask.push_back(got);
        hits += got;
        mismatches += expected != got;
      }
    }
    EXPECT_LE(mismatches, 2) << c.flags;  // grazing rays may round either way
    EXPECT_GT(hits, 20) << c.flags;
    masks.push_back(mask);
  }
  // The side views see the thin z extent across: far fewer pixels than the front.
  const auto count = [](const std::vector<bool>& m) {
    return std::count(m.begin(), m.end(), true);
  };
  EXPECT_LT(2 * count(masks[1]), count(masks[0]));
}

TEST(CliRender, CameraFlagsThatConflict) {
  ScratchDir dir;
  write_file(dir / "still.json", kStill);
  const std::string base = "render " + shell_quote((dir / "still.json").string()) + " -o " +
                           shell_quote((dir / "o.png").string()) + " ";
  const std::pair<const char*, const char*> cases[] = {
      {"--view left --azimuth 10", "--view excludes --azimuth"},
      {"--eye 0 0 -6 --distance 3", "excludes"},
      {"--up 0 -1 0", "--up requires --eye"},
      {"--view sideways", "--view"},
      {"--elevation 95", "--elevation: must be in [-90, 90]"},
      {"--eye 0 0 0", "--eye: must not be the box centre"},
      {"--eye 0 0 -6 --up 0 0 1", "--up: must not be zero or parallel"},
  };
  for (const auto& [flags, message] : cases) {
    const CliRun r = run_cli(dir, base + flags);
    EXPECT_EQ(r.exit_code, 2) << flags;
    EXPECT_TRUE(contains(r.err, message)) << flags << ": " << r.err;
  }
  write_file(dir / "keyed.json", R"({
    "image": {"width": 4, "height": 4},
    "volumes": {"c": {"constant": 1.0}},
    "passes": [{"emission": "c", "absorption": "c"}],
    "animation": {"frames": 3, "camera_keyframes": [{"frame": 0, "view": "left"},
                                                    {"frame": 2, "view": "back"}]}
  })");
  const CliRun r = run_cli(dir, "render " + shell_quote((dir / "keyed.json").string()) + " -o " +
                                    shell_quote((dir / "k.png").string()) + " --view top");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "--view: the scene's animation keys the camera's orientation"))
      << r.err;
}

// --- Progress of a still ---

/// `volren ARGS` on a pseudo-terminal: everything it writes to it (stdout and stderr).
std::string run_on_pty(const std::vector<std::string>& args, int& exit_code) {
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    std::vector<char*> argv;
    std::string tool = VOLREN_CLI_PATH;
    argv.push_back(tool.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(tool.c_str(), argv.data());
    _exit(127);
  }
  std::string out;
  if (pid < 0) {
    exit_code = -1;
    return out;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(master, buf, sizeof buf);
    if (n > 0) {
      out.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;  // EIO once the child has closed the terminal
    }
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

// A still that takes about two seconds at one thread on a 2-core VM: rays of about 2000 samples
// each (an explicit step) through a table without empty space, absorbing too little to stop
// early. The .npy output writes in no time, so the time -v reports is the render's.
const char* const kSlowStill = R"({
  "image": {"width": 600, "height": 600},
  "camera": {"focal_length": 1.5},
  "volumes": {"t": {"henyey_greenstein": {"size": 24, "g": 0.3}}},
  "passes": [{"emission": "t", "absorption": "t", "factors": {"absorption": 0.01},
              "step": 0.001}]
})";

/// The seconds of "volren: render time X s" in `text`, or -1.
double render_seconds(const std::string& text) {
  const std::string key = "volren: render time ";
  const std::size_t at = text.find(key);
  return at == std::string::npos ? -1.0 : std::atof(text.c_str() + at + key.size());
}

TEST(CliProgress, SlowStillShowsABarOnATerminalOnly) {
  ScratchDir dir;
  write_file(dir / "slow.json", kSlowStill);
  const std::string scene = (dir / "slow.json").string();
  const std::string out = (dir / "slow.npy").string();
  int code = -1;
  const std::string tty =
      run_on_pty({"render", scene, "-o", out, "--backend", "cpu", "--threads", "1", "-v"}, code);
  ASSERT_EQ(code, 0) << tty;
  const double seconds = render_seconds(tty);
  ASSERT_GT(seconds, 0.0) << tty;
  // The bar waits a second (cli/terminal.hpp); a much faster machine only sees the wait.
  if (seconds > 1.3) {
    EXPECT_TRUE(contains(tty, "\rvolren: rendering [")) << tty;
    EXPECT_TRUE(contains(tty, "100%")) << tty;
  } else if (seconds < 0.9) {
    EXPECT_FALSE(contains(tty, "rendering [")) << tty;
  }

  // The same render with stderr on a pipe (a file) shows no bar, however long it takes.
  const CliRun piped = run_cli(dir, "render " + shell_quote(scene) + " -o " + shell_quote(out) +
                                        " --backend cpu --threads 1 -v");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_GT(render_seconds(piped.err), 0.0) << piped.err;
  EXPECT_FALSE(contains(piped.err, "rendering")) << piped.err;
  EXPECT_FALSE(contains(piped.err, "\r")) << piped.err;

  // A quick still on a terminal shows nothing.
  write_file(dir / "quick.json", kStill);
  const std::string quick = run_on_pty(
      {"render", (dir / "quick.json").string(), "-o", (dir / "q.png").string(), "--backend", "cpu"},
      code);
  ASSERT_EQ(code, 0) << quick;
  EXPECT_FALSE(contains(quick, "rendering")) << quick;
}

#endif  // VOLREN_CLI_PATH

}  // namespace
