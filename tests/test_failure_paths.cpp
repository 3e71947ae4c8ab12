// Failure paths of every output writer: a write that fails part-way -- here because
// the file size limit (RLIMIT_FSIZE, what `ulimit -f` sets; a full disk behaves the same for
// the writer) is hit -- throws Error(io) naming the target, leaves an existing file at the
// target untouched and leaves no temporary behind. The CLI reports it with exit code 2.
//
// Each failing write runs in a forked child so the limit does not touch the test process.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "support/cli_run.hpp"
#include "support/png_read.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/image.hpp"
#include "volren/io.hpp"
#include "volren/movie.hpp"
#include "volren/volume.hpp"

namespace {

namespace fs = std::filesystem;
using volren::test::ScratchDir;

constexpr rlim_t kFileLimit = 16 * 1024;  // every output below is several times larger
constexpr const char* kGood = "an existing good file\n";

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// An image whose PNG does not compress below the limit either (a hash per channel).
volren::Image noisy_image(int w, int h, std::uint32_t seed = 12345) {
  volren::Image img(w, h);
  std::uint32_t x = seed;
  for (float& v : img.rgba) {
    x = x * 1664525u + 1013904223u;
    v = static_cast<float>(x >> 8) / static_cast<float>(1u << 24);
  }
  return img;
}

volren::Volume noisy_volume() {
  std::vector<float> data(32 * 32 * 8);
  std::uint32_t x = 777;
  for (float& v : data) {
    x = x * 1664525u + 1013904223u;
    v = static_cast<float>(x >> 8) / static_cast<float>(1u << 24);
  }
  return volren::Volume::from_vector(volren::Dims{32, 32, 8}, std::move(data));
}

struct ChildResult {
  bool threw_io = false;
  std::string argument;
  std::string message;
  std::string other;  // anything unexpected
};

// Runs `write` in a child under the file size limit; reports how it failed.
ChildResult run_limited(const std::function<void()>& write) {
  int fds[2];
  if (pipe(fds) != 0) return {false, "", "", "pipe failed"};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    std::string report;
    // Ignored, so the kernel's answer to an oversized write is EFBIG, as on a full disk
    // ENOSPC, instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{};
    getrlimit(RLIMIT_FSIZE, &lim);
    lim.rlim_cur = kFileLimit;
    if (setrlimit(RLIMIT_FSIZE, &lim) != 0) {
      report = "O\nsetrlimit failed";
    } else {
      try {
        write();
        report = "O\nthe write succeeded";
      } catch (const volren::Error& e) {
        report = std::string(e.category() == volren::ErrorCategory::io ? "I" : "O") + "\n" +
                 e.argument() + "\n" + e.what() + " [category " + volren::to_string(e.category()) +
                 "]";
      } catch (const std::exception& e) {
        report = std::string("O\nnot a volren::Error: ") + e.what();
      }
    }
    const char* p = report.data();
    std::size_t left = report.size();
    while (left > 0) {
      const ssize_t n = ::write(fds[1], p, left);
      if (n <= 0) break;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;)
    text.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ChildResult r;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    r.other = "child died (status " + std::to_string(status) + ")";
    return r;
  }
  const auto first = text.find('\n');
  const auto second = first == std::string::npos ? first : text.find('\n', first + 1);
  if (second == std::string::npos) {
    r.other = text.empty() ? "no report" : text.substr(first == std::string::npos ? 0 : first + 1);
    return r;
  }
  r.threw_io = text.substr(0, first) == "I";
  r.argument = text.substr(first + 1, second - first - 1);
  r.message = text.substr(second + 1);
  if (!r.threw_io) r.other = r.message;
  return r;
}

struct Writer {
  const char* name;
  const char* file;  // target file name; may hold a %04d pattern for sequences
  bool available;
  std::function<void(const fs::path&)> write;
};

std::vector<Writer> writers() {
  const volren::Image image = noisy_image(128, 128);  // 256 KiB of floats, 48 KiB as 8-bit PNG
  const volren::Volume volume = noisy_volume();       // 32 KiB of floats
  std::vector<Writer> w;
  w.push_back({"npy", "out.npy", true, [=](const fs::path& p) { volren::write_npy(p, image); }});
  w.push_back(
      {"png8", "out.png", true, [=](const fs::path& p) { volren::write_png(p, image, 8); }});
  w.push_back(
      {"png16", "out.png", true, [=](const fs::path& p) { volren::write_png(p, image, 16); }});
  w.push_back({"display_png", "out.png", true,
               [=](const fs::path& p) { volren::write_display_png(p, image); }});
  w.push_back({"raw", "out.raw", true, [=](const fs::path& p) { volren::write_raw(p, volume); }});
  w.push_back({"text", "out.json", true,
               [](const fs::path& p) { volren::write_text_file(p, std::string(64 * 1024, 'x')); }});
  w.push_back({"hdf5", "out.h5", volren::have_hdf5(), [=](const fs::path& p) {
                 // The overload that replaces a file (the other one adds to an HDF5 file).
                 volren::write_hdf5(p, std::vector<volren::Hdf5Dataset>{{"/volume", volume, {}}});
               }});
  w.push_back({"tiff_stack", "out.tif", volren::have_tiff(),
               [=](const fs::path& p) { volren::write_tiff_stack(p, volume); }});
  w.push_back({"tiff_float", "out.tif", volren::have_tiff(),
               [=](const fs::path& p) { volren::write_tiff_float(p, image); }});
  w.push_back({"nrrd", "out.nrrd", volren::have_nrrd(),
               [=](const fs::path& p) { volren::write_nrrd(p, volume); }});
  w.push_back({"png_sequence", "out_0000.png", true, [=](const fs::path& p) {
                 // One frame: the pattern's first file is the target.
                 volren::MovieWriter movie(p.parent_path() / "out_%04d.png", 128, 128, 24.0);
                 movie.add_frame(image);
                 movie.close();
               }});
  w.push_back({"mp4", "out.mp4", volren::MovieWriter::mp4_supported(), [=](const fs::path& p) {
                 volren::MovieWriter movie(p, 128, 128, 24.0);
                 for (std::uint32_t i = 0; i < 8; ++i)
                   movie.add_frame(noisy_image(128, 128, 100u + i));
                 movie.close();
               }});
  return w;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

class WriterFailure : public ::testing::TestWithParam<std::size_t> {};

TEST_P(WriterFailure, FileSizeLimitKeepsTheOldFileAndNamesTheTarget) {
  const Writer w = writers()[GetParam()];
  if (!w.available) GTEST_SKIP() << w.name << " is not part of this build";
  ScratchDir dir;
  const fs::path target = dir.write(w.file, kGood);

  const ChildResult r = run_limited([&] { w.write(target); });
  EXPECT_TRUE(r.other.empty()) << w.name << ": " << r.other;
  EXPECT_TRUE(r.threw_io) << w.name;
  EXPECT_EQ(r.argument, target.string()) << w.name << ": " << r.message;
  // The OS's reason where the writer can know it (libtiff and teem report only that a write
  // failed).
  EXPECT_TRUE(contains(r.message, "File too large") || contains(r.message, "write"))
      << w.name << ": " << r.message;

  EXPECT_TRUE(ScratchDir::read(target) == kGood) << w.name << ": the old file was changed";
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{w.file}) << w.name << " left files";
}

TEST_P(WriterFailure, WithoutALimitTheSameWriteSucceeds) {
  // The control: the writes above fail because of the limit, not for another reason.
  const Writer w = writers()[GetParam()];
  if (!w.available) GTEST_SKIP() << w.name << " is not part of this build";
  ScratchDir dir;
  const fs::path target = dir.write(w.file, kGood);
  w.write(target);
  EXPECT_GT(fs::file_size(target), kFileLimit) << w.name;
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{w.file}) << w.name << " left files";
}

INSTANTIATE_TEST_SUITE_P(AllWriters, WriterFailure,
                         ::testing::Range<std::size_t>(0, writers().size()),
                         [](const auto& info) { return std::string(writers()[info.param].name); });

// PNG sequences are written on worker threads: a frame that fails (here frame
// 5, the only one over the file size limit) is reported by name, from a later
// add_frame() or from close(), and frames_written() counts the frames before it.
// A sequence that fails commits none of its frames: the files of an earlier
// sequence stay as they were.
TEST(WriterFailure, PngSequenceReportsTheFirstFailedFrame) {
  ScratchDir dir;
  const fs::path pattern = dir / "f_%04d.png";
  dir.write("f_0000.png", kGood);  // the first frame of an earlier sequence
  const ChildResult r = run_limited([&] {
    volren::MovieWriter movie(pattern, 128, 128, 24.0);
    try {
      for (std::uint32_t i = 0; i < 12; ++i) {
        // Flat frames compress far below the limit; the noisy one cannot.
        movie.add_frame(i == 5 ? noisy_image(128, 128) : volren::Image(128, 128));
      }
      movie.close();
    } catch (const volren::Error& e) {
      // The child reports the count through the message it prints.
      throw volren::Error(
          e.category(), e.argument(),
          std::string(e.what()) + " [written " + std::to_string(movie.frames_written()) + "]");
    }
  });
  EXPECT_TRUE(r.other.empty()) << r.other;
  EXPECT_TRUE(r.threw_io);
  EXPECT_EQ(r.argument, volren::MovieWriter::sequence_path(pattern, 5).string()) << r.message;
  EXPECT_TRUE(contains(r.message, "[written 5]")) << r.message;
  EXPECT_EQ(ScratchDir::read(volren::MovieWriter::sequence_path(pattern, 0)), kGood);
  for (int k = 1; k < 12; ++k) {
    EXPECT_FALSE(fs::exists(volren::MovieWriter::sequence_path(pattern, k))) << k;
  }
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"f_0000.png"}) << "left a temporary";
}

TEST(WriterErrors, MissingDirectoryAndDirectoryTargetNameTheFile) {
  ScratchDir dir;
  const volren::Image image = noisy_image(4, 4);
  for (const fs::path& target : {dir / "no_such_dir" / "out.npy", dir.path()}) {
    try {
      volren::write_npy(target, image);
      ADD_FAILURE() << "wrote " << target;
    } catch (const volren::Error& e) {
      EXPECT_EQ(e.category(), volren::ErrorCategory::io);
      EXPECT_EQ(e.argument(), target.string());
    }
  }
}

#if defined(VOLREN_CLI_PATH)

using volren::test::shell_quote;

struct CliResult {
  int exit_code = -1;
  int signal = 0;
  std::string err;
};

CliResult run_cli_limited(const ScratchDir& dir, const std::string& args, bool ignore_xfsz) {
  const fs::path err = dir / "stderr.txt.log";
  // The limit is in 512- or 1024-byte blocks depending on the shell: 4 is far below any output.
  // stderr is redirected before the limit applies to the CLI only (a subshell).
  const std::string cmd = "(" + std::string(ignore_xfsz ? "trap '' XFSZ; " : "") +
                          "ulimit -f 4; exec " + shell_quote(VOLREN_CLI_PATH) + " " + args +
                          ") 2>" + shell_quote(err.string()) + " >/dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
    // sh reports a child killed by signal N as exit status 128 + N.
    if (r.exit_code > 128) r.signal = r.exit_code - 128;
  }
  r.err = ScratchDir::read(err);
  fs::remove(err);
  return r;
}

fs::path example(const char* name) {
  return fs::path(VOLREN_SOURCE_DIR) / "examples" / "scenes" / name;
}

TEST(CliFailure, FullOutputExitsTwoNamingTheFileAndKeepsTheOldOne) {
  ScratchDir dir;
  for (const char* name : {"cube.npy"}) {
    const fs::path out = dir.write(name, kGood);
    // The CLI itself ignores SIGXFSZ, so it needs no help from the shell.
    const CliResult r = run_cli_limited(
        dir,
        "render " + shell_quote(example("constant_cube.json").string()) + " -o " +
            shell_quote(out.string()) + " --backend cpu --threads 1 --width 256 --height 256",
        false);
    EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal << "; " << r.err;
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, out.string())) << r.err;
    EXPECT_TRUE(contains(r.err, "File too large")) << r.err;
    EXPECT_EQ(ScratchDir::read(out), kGood);
  }
  std::vector<std::string> names = listing(dir.path());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"cube.npy"}));
}

// An animated scene that would take minutes to render: many frames of a phantom. `output` is
// its "output" (per-image normalization sends frames out as they are rendered).
std::string slow_movie_scene(const std::string& output = R"({"normalize": "image"})") {
  return R"({"image": {"width": 96, "height": 64}, "backend": "cpu",
    "lights": [{"position": [0, 15, -15]}],
    "volumes": {"a": {"phantom": {"channel": "anatomy", "size": [48, 30, 30]}},
                "hg": {"henyey_greenstein": {"size": 16}}},
    "passes": [{"emission": "a", "absorption": "a", "illumination": "hg"}],
    "animation": {"frames": 2000, "fps": 24, "rotate_per_frame": [0, 0.18, 0]},
    "output": )" +
         output + "}";
}

struct Interrupted {
  int exit_code = -1;
  int term_signal = 0;
  std::string err;
};

// Starts `volren render SCENE -o OUT`, waits until `started(dir)` is true, sends `signal` and
// waits for the process.
Interrupted interrupt_cli(const ScratchDir& dir, const fs::path& scene, const fs::path& out,
                          const std::function<bool(pid_t)>& started, int signal = SIGINT) {
  const fs::path err = dir / "stderr.log";
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    execl(VOLREN_CLI_PATH, VOLREN_CLI_PATH, "render", scene.c_str(), "-o", out.c_str(), "--threads",
          "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  Interrupted r;
  bool sent = false;
  for (int i = 0; i < 6000 && !sent; ++i) {  // up to 60 s for the first frame
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      r.err = "exited before it could be interrupted: " + ScratchDir::read(err);
      return r;
    }
    if (started(pid)) {
      kill(pid, signal);
      sent = true;
    } else {
      usleep(10000);
    }
  }
  if (!sent) kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.term_signal = WTERMSIG(status);
  r.err = ScratchDir::read(err);
  fs::remove(err);
  return r;
}

Interrupted interrupt_cli(const ScratchDir& dir, const fs::path& scene, const fs::path& out,
                          const std::function<bool()>& started, int signal = SIGINT) {
  return interrupt_cli(dir, scene, out, [&](pid_t) { return started(); }, signal);
}

/// CPU seconds (user + system) a running child has used, from /proc/PID/stat; 0 when unknown.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return 0;
  std::istringstream fields(stat.substr(close + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {  // fields 14 and 15: utime, stime
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

bool complete_png(const std::string& bytes) {
  static const std::string sig = "\x89PNG\r\n\x1a\n";
  static const std::string iend("IEND\xae\x42\x60\x82", 8);
  return bytes.size() > sig.size() + iend.size() && bytes.compare(0, sig.size(), sig) == 0 &&
         bytes.compare(bytes.size() - iend.size(), iend.size(), iend) == 0;
}

/// The frames of pattern f_%04d.png in `dir`: checks they are whole PNGs numbered 0..n-1
/// without gaps and nothing else is there; returns n.
std::size_t whole_frames(const ScratchDir& dir) {
  std::vector<std::string> names = listing(dir.path());
  std::sort(names.begin(), names.end());
  std::size_t frames = 0;
  for (const std::string& name : names) {
    if (name == "movie.json") continue;
    char expected[32];
    std::snprintf(expected, sizeof expected, "f_%04zu.png", frames);
    EXPECT_EQ(name, expected);
    EXPECT_TRUE(complete_png(ScratchDir::read(dir / name))) << name << " is not a whole PNG";
    ++frames;
  }
  return frames;
}

/// "interrupted: N of 2000 frames written to PATTERN (f_0000.png to f_00NN.png)".
std::string kept_message(const fs::path& pattern, std::size_t frames) {
  char last[32];
  std::snprintf(last, sizeof last, "f_%04zu.png", frames - 1);
  return "interrupted: " + std::to_string(frames) + " of 2000 frames written to " +
         pattern.string() + " (f_0000.png" + (frames > 1 ? std::string(" to ") + last : "") + ")";
}

/// True once `dir` holds a file whose name starts with `prefix` (a frame's temporary: the
/// frames of a sequence are renamed into place when it is closed).
bool has_file_starting(const ScratchDir& dir, const std::string& prefix) {
  for (const auto& e : fs::directory_iterator(dir.path())) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  }
  return false;
}

/// True once frame 1 of f_%04d.png is written: it waits in a temporary of its own until the
/// sequence is closed (or, written directly, is a PNG).
bool second_frame_written(const ScratchDir& dir) {
  return has_file_starting(dir, "f_0001.png.tmp-") ||
         complete_png(ScratchDir::read(dir / "f_0001.png"));
}

/// Frames `first` .. `last - 1` of an earlier sequence f_NNNN.png holding kGood.
void earlier_frames(const ScratchDir& dir, int first, int last) {
  for (int k = first; k < last; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%04d.png", k);
    dir.write(name, kGood);
  }
}

// The interrupted sequence replaces an earlier one of 2000 frames: the frames it did not reach
// are removed (they would mix with the new ones), and the message says so.
TEST(CliInterrupt, PngSequenceStopsAfterACompleteFrameWithStatus130) {
  ScratchDir dir;
  const fs::path scene = dir.write("movie.json", slow_movie_scene());
  const fs::path pattern = dir / "f_%04d.png";
  earlier_frames(dir, 0, 2000);
  const Interrupted r =
      interrupt_cli(dir, scene, pattern, [&] { return second_frame_written(dir); });
  EXPECT_EQ(r.term_signal, 0) << "killed by signal " << r.term_signal << "; " << r.err;
  EXPECT_EQ(r.exit_code, 130) << r.err;  // 128 + SIGINT, as shells report it
  // Every frame on disk is whole and new, the frames are 0..n-1 without gaps, the run stopped
  // early, and no temporary file is left; the message counts exactly the frames on disk.
  const std::size_t frames = whole_frames(dir);
  EXPECT_GE(frames, 2u);
  EXPECT_LT(frames, 2000u);
  const std::string expected = kept_message(pattern, frames);
  EXPECT_TRUE(contains(r.err, expected)) << "expected \"" << expected << "\" in: " << r.err;
  char first_removed[32];
  std::snprintf(first_removed, sizeof first_removed, "f_%04zu.png", frames);
  const std::string removed = "; removed " + std::to_string(2000 - frames) +
                              " frames of an earlier sequence (" + first_removed +
                              " to f_1999.png)";
  EXPECT_TRUE(contains(r.err, removed)) << "expected \"" << removed << "\" in: " << r.err;
}

// SIGHUP (the terminal or the ssh session went away) stops the render like SIGTERM.
TEST(CliInterrupt, HangupStopsLikeTerminateWithStatus129) {
  ScratchDir dir;
  const fs::path scene = dir.write("movie.json", slow_movie_scene());
  const fs::path pattern = dir / "f_%04d.png";
  const Interrupted r = interrupt_cli(
      dir, scene, pattern, [&] { return second_frame_written(dir); }, SIGHUP);
  EXPECT_EQ(r.term_signal, 0) << "killed by signal " << r.term_signal << "; " << r.err;
  EXPECT_EQ(r.exit_code, 129) << r.err;  // 128 + SIGHUP
  const std::size_t frames = whole_frames(dir);
  EXPECT_GE(frames, 2u);
  EXPECT_TRUE(contains(r.err, kept_message(pattern, frames))) << r.err;
}

// Sequence normalization keeps every frame until the last is rendered; an interrupt then
// finishes and writes the frames rendered so far, normalized over them.
TEST(CliInterrupt, SequenceNormalizedMovieKeepsTheFramesRenderedWithStatus143) {
  ScratchDir dir;
  const fs::path scene = dir.write("movie.json", slow_movie_scene(R"({"normalize": "sequence"})"));
  const fs::path pattern = dir / "f_%04d.png";
  // Nothing is written before the interrupt; give it time for a few frames (a frame takes
  // milliseconds): one second of its own CPU time, so that a loaded machine cannot interrupt it
  // before its first frame.
  const Interrupted r = interrupt_cli(
      dir, scene, pattern, [&](pid_t pid) { return cpu_seconds(pid) >= 1.0; }, SIGTERM);
  EXPECT_EQ(r.term_signal, 0) << "killed by signal " << r.term_signal << "; " << r.err;
  EXPECT_EQ(r.exit_code, 143) << r.err;  // 128 + SIGTERM
  const std::size_t frames = whole_frames(dir);
  ASSERT_GE(frames, 1u) << r.err;
  EXPECT_LT(frames, 2000u);
  const std::string expected = kept_message(pattern, frames) + "; normalized over the " +
                               std::to_string(frames) + " frames rendered before the interrupt";
  EXPECT_TRUE(contains(r.err, expected)) << "expected \"" << expected << "\" in: " << r.err;
  // Normalized over the frames written: the brightest colour value among them is white.
  int brightest = 0;
  for (std::size_t f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%04zu.png", f);
    brightest = std::max(brightest, volren::test::read_png(dir / name).max());
  }
  EXPECT_EQ(brightest, 255);
}

TEST(CliInterrupt, Mp4KeepsTheFramesEncodedAndLeavesNoTemporary) {
  if (!volren::MovieWriter::mp4_supported()) GTEST_SKIP() << "no MP4 support in this build";
  ScratchDir dir;
  const fs::path scene = dir.write("movie.json", slow_movie_scene());
  const fs::path out = dir.write("movie.mp4", kGood);
  // The encoder's temporary grows once frames are encoded. A file may go between listing and
  // asking for its size: error codes, not exceptions.
  const auto temporary_grew = [&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir.path(), ec)) {
      const std::string name = e.path().filename().string();
      if (name == "movie.json" || name == "movie.mp4" || name == "stderr.log") continue;
      std::error_code fe;
      const bool regular = e.is_regular_file(fe);
      const std::uintmax_t size = regular && !fe ? fs::file_size(e.path(), fe) : 0;
      if (!fe && size > 0) return true;
    }
    return false;
  };
  const Interrupted r = interrupt_cli(dir, scene, out, temporary_grew);
  EXPECT_EQ(r.term_signal, 0) << "killed by signal " << r.term_signal << "; " << r.err;
  EXPECT_EQ(r.exit_code, 130) << r.err;
  // The movie holds the frames encoded before the interrupt: an MP4 (its "ftyp" box first)
  // replaced the old file, and the message counts its frames.
  const std::string bytes = ScratchDir::read(out);
  EXPECT_TRUE(bytes.size() > 8 && bytes.compare(4, 4, "ftyp") == 0) << "not an MP4";
  const std::string prefix = "interrupted: ";
  const std::size_t at = r.err.find(prefix);
  ASSERT_NE(at, std::string::npos) << r.err;
  const int frames = std::atoi(r.err.c_str() + at + prefix.size());
  EXPECT_GE(frames, 1) << r.err;
  EXPECT_LT(frames, 2000) << r.err;
  EXPECT_TRUE(contains(r.err, " of 2000 frames written to " + out.string())) << r.err;
  std::vector<std::string> names = listing(dir.path());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"movie.json", "movie.mp4"}));
}

// SIGKILL cannot be caught: the encoder's temporary stays behind. The next render of the same
// movie removes it, since its process no longer exists.
TEST(CliInterrupt, AKilledRenderLeavesATemporaryTheNextRenderRemoves) {
  if (!volren::MovieWriter::mp4_supported()) GTEST_SKIP() << "no MP4 support in this build";
  ScratchDir dir;
  const fs::path scene = dir.write("movie.json", slow_movie_scene());
  const fs::path out = dir.write("movie.mp4", kGood);
  const Interrupted r = interrupt_cli(
      dir, scene, out, [&] { return has_file_starting(dir, "movie.mp4.tmp-"); }, SIGKILL);
  EXPECT_EQ(r.term_signal, SIGKILL) << r.err;
  std::vector<std::string> names = listing(dir.path());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names[2].rfind("movie.mp4.tmp-", 0), 0u) << names[2];
  EXPECT_EQ(ScratchDir::read(out), kGood);

  const volren::test::CliRun again =
      volren::test::run_cli(dir, "render " + shell_quote(scene.string()) + " -o " +
                                     shell_quote(out.string()) + " --frames 0:2 --threads 1");
  EXPECT_EQ(again.exit_code, 0) << again.err;
  names = listing(dir.path());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"movie.json", "movie.mp4"}));
  EXPECT_NE(ScratchDir::read(out), kGood);
}

#endif  // VOLREN_CLI_PATH

}  // namespace
