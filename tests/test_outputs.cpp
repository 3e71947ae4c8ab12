// What the writers leave on disk around the file they write: a replaced file keeps its
// permissions; every writer has a temporary of its own; temporaries of killed processes are
// removed by the next writer of the same target, and nothing else is; the frames of a PNG
// sequence and a movie's companion PNGs appear when the movie is closed, and a sequence leaves
// no frame of an earlier one mixed with its own; HDF5 datasets are written into or replaced
// when asked but groups never; targets are checked before a render starts.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "support/scratch_dir.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/frames.hpp"
#include "volren/io.hpp"
#include "volren/movie.hpp"
#include "volren/scene.hpp"

namespace {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;
using volren::Image;
using volren::MovieWriter;
using volren::Scene;
using volren::Volume;
using volren::test::ScratchDir;

constexpr const char* kOld = "a file of an earlier render\n";

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

mode_t mode_of(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_mode & 07777;
}

mode_t current_umask() {
  const mode_t m = ::umask(022);
  ::umask(m);
  return m;
}

bool is_png(const fs::path& p) { return ScratchDir::read(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

Image gradient_image(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float* p = img.pixel(x, y);
      p[0] = static_cast<float>(x) / static_cast<float>(w);
      p[1] = static_cast<float>(y) / static_cast<float>(h);
      p[2] = 0.5f;
      p[3] = 1.0f;
    }
  }
  return img;
}

Volume small_volume(float value = 0.25f, volren::Dims dims = {4, 3, 2}) {
  return Volume::from_vector(dims, std::vector<float>(dims.count(), value));
}

struct Writer {
  const char* name;
  const char* file;  // the target; a PNG sequence's first frame
  bool available;
  std::function<void(const fs::path&)> write;
};

std::vector<Writer> writers() {
  const Image image = gradient_image(16, 12);
  const Volume volume = small_volume();
  return {
      {"npy", "out.npy", true, [=](const fs::path& p) { volren::write_npy(p, image); }},
      {"png", "out.png", true, [=](const fs::path& p) { volren::write_png(p, image); }},
      {"display_png", "out.png", true,
       [=](const fs::path& p) { volren::write_display_png(p, image); }},
      {"raw", "out.raw", true, [=](const fs::path& p) { volren::write_raw(p, volume); }},
      {"text", "out.json", true, [](const fs::path& p) { volren::write_text_file(p, "{}\n"); }},
      {"hdf5_new_file", "out.h5", volren::have_hdf5(),
       [=](const fs::path& p) {
         volren::write_hdf5(p, std::vector<volren::Hdf5Dataset>{{"/v", volume, {}}});
       }},
      {"tiff", "out.tif", volren::have_tiff(),
       [=](const fs::path& p) { volren::write_tiff_stack(p, volume); }},
      {"nrrd", "out.nrrd", volren::have_nrrd(),
       [=](const fs::path& p) { volren::write_nrrd(p, volume); }},
      {"png_sequence", "out_0000.png", true,
       [=](const fs::path& p) {
         MovieWriter movie(p.parent_path() / "out_%04d.png", 16, 12, 24.0);
         movie.add_frame(image);
         movie.close();
       }},
      {"mp4", "out.mp4", MovieWriter::mp4_supported(),
       [=](const fs::path& p) {
         MovieWriter movie(p, 16, 12, 24.0);
         movie.add_frame(image);
         movie.close();
       }},
  };
}

// ---- permissions ------------------------------------------------------------------------------

TEST(OutputPermissions, AReplacedFileKeepsItsModeAndANewOneGetsTheUmasks) {
  const mode_t fresh = 0666 & ~current_umask();
  for (const Writer& w : writers()) {
    if (!w.available) continue;
    ScratchDir dir;
    const fs::path target = dir.write(w.file, kOld);
    ASSERT_EQ(::chmod(target.c_str(), 0600), 0);
    w.write(target);
    EXPECT_NE(ScratchDir::read(target), kOld) << w.name << ": not replaced";
    EXPECT_EQ(mode_of(target), 0600u) << w.name;
    ASSERT_EQ(::chmod(target.c_str(), 0640), 0);
    w.write(target);
    EXPECT_EQ(mode_of(target), 0640u) << w.name;
    fs::remove(target);
    w.write(target);
    EXPECT_EQ(mode_of(target), fresh) << w.name << ": a new file";
    EXPECT_EQ(listing(dir.path()), std::vector<std::string>{w.file}) << w.name;
  }
}

TEST(OutputPermissions, TheTemporaryIsNoMoreReadableThanTheTarget) {
  ScratchDir dir;
  const fs::path target = dir.write("secret.npy", kOld);
  ASSERT_EQ(::chmod(target.c_str(), 0600), 0);
  volren::io_detail::AtomicFile file(target);
  EXPECT_EQ(mode_of(file.temporary()), 0600u);
  if (MovieWriter::mp4_supported()) {
    const fs::path movie = dir.write("secret.mp4", kOld);
    ASSERT_EQ(::chmod(movie.c_str(), 0600), 0);
    MovieWriter writer(movie, 16, 12, 24.0);
    writer.add_frame(gradient_image(16, 12));
    for (const std::string& name : listing(dir.path())) {
      if (name.rfind("secret.mp4.tmp-", 0) == 0) {
        EXPECT_EQ(mode_of(dir / name), 0600u) << name;
      }
    }
  }
}

// ---- temporaries ------------------------------------------------------------------------------

TEST(Temporaries, EveryWriterOfOneTargetHasItsOwn) {
  ScratchDir dir;
  const fs::path target = dir / "same.json";
  volren::io_detail::AtomicFile a(target);
  volren::io_detail::AtomicFile b(target);
  EXPECT_NE(a.temporary(), b.temporary());
  a.write("A", 1);
  b.write("B", 1);
  a.commit();
  EXPECT_EQ(ScratchDir::read(target), "A");
  b.commit();
  EXPECT_EQ(ScratchDir::read(target), "B");
  EXPECT_EQ(listing(dir.path()), std::vector<std::string>{"same.json"});
}

/// The pid of a process that has just exited (and been reaped).
pid_t dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  int status = 0;
  waitpid(pid, &status, 0);
  return pid;
}

TEST(Temporaries, StaleOnesOfDeadProcessesAreRemovedAndNothingElse) {
  if (!volren::have_hdf5()) GTEST_SKIP() << "no HDF5 in this build";
  ScratchDir dir;
  const std::string dead = std::to_string(dead_pid());
  const std::string self = std::to_string(::getpid());
  ASSERT_EQ(::kill(static_cast<pid_t>(std::stoi(dead)), 0), -1) << "pid " << dead << " reused";
  const std::vector<std::string> stale = {
      "out.npy.tmp-" + dead + ".3",                                 // this version's name
      "out.npy.tmp-" + dead,                                        // earlier versions'
      ".tmp-" + dead + ".4-big.h5",    ".tmp-" + dead + "-big.h5",  // names keeping the extension
      "f_0003.png.tmp-" + dead + ".1", "f_0120.png.tmp-" + dead,    // frames of a sequence
  };
  const std::vector<std::string> kept = {
      "out.npy.tmp-1.2",                 // pid 1 exists
      "out.npy.tmp-" + self + ".777",    // this process's
      "out.npy.tmp-" + dead + ".x",      // not the naming scheme
      "out.npy.tmp-" + dead + ".3.bak",  //
      "out.npy.tmp-0.1",                 // no pid
      "other.npy.tmp-" + dead + ".1",    // another target's
      ".tmp-" + dead + "-5-big.h5",      // a temporary of "5-big.h5"
      ".tmp-" + dead + ".4-other.h5",    //
      "f_3.png.tmp-" + dead + ".1",      // not a name of the pattern f_%04d.png
      "g_0003.png.tmp-" + dead + ".1",   //
  };
  for (const std::string& name : stale) dir.write(name, kOld);
  for (const std::string& name : kept) dir.write(name, kOld);
  fs::create_directory(dir / ("out.npy.tmp-" + dead + ".9"));  // not a regular file
  fs::create_symlink(dir / "out.npy.tmp-1.2", dir / ("out.npy.tmp-" + dead + ".8"));

  volren::write_npy(dir / "out.npy", gradient_image(4, 4));
  // Through TemporaryOutput, the temporaries of the libraries that write by name.
  volren::write_hdf5(dir / "big.h5", std::vector<volren::Hdf5Dataset>{{"/v", small_volume(), {}}});
  {
    MovieWriter sequence(dir / "f_%04d.png", 4, 4, 24.0);  // opening it removes its frames'
  }

  std::vector<std::string> expected = kept;
  for (const std::string& name : {std::string("out.npy"), std::string("big.h5"),
                                  "out.npy.tmp-" + dead + ".9", "out.npy.tmp-" + dead + ".8"}) {
    expected.push_back(name);
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(listing(dir.path()), expected);
}

// ---- targets checked before rendering ---------------------------------------------------------

/// A still scene whose render fails (a NaN voxel, not allowed): a render_file that reaches the
/// renderer throws invalid_argument, one that checks the target first throws io.
Scene unrenderable_scene(const std::string& animation = "") {
  Scene s = volren::parse_scene(
      R"({"image": {"width": 8, "height": 6}, "volumes": {"v": {"constant": 1.0}},
          "passes": [{"emission": "v", "absorption": "v"}])" +
          animation + "}",
      {});
  s.passes[0].emission = Volume::from_vector(
      {2, 2, 2}, std::vector<float>{0, 1, 2, std::numeric_limits<float>::quiet_NaN(), 4, 5, 6, 7});
  return s;
}

volren::Renderer cpu() { return volren::Renderer({.backend = volren::Backend::cpu, .threads = 1}); }

TEST(OutputTargets, ADirectoryAsTargetOrParentFailsBeforeRendering) {
  ScratchDir dir;
  volren::Renderer r = cpu();
  fs::create_directory(dir / "x.png");
  dir.write("file", kOld);
  for (const fs::path& target : {dir / "x.png", dir / "file" / "y.png", dir / "none" / "z.npy"}) {
    try {
      (void)volren::render_file(r, unrenderable_scene(), target);
      ADD_FAILURE() << "rendered into " << target;
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::io) << e.what();
      EXPECT_EQ(e.argument(), target.string());
    }
  }
}

TEST(OutputTargets, AnUnwritableDirectoryFailsBeforeRendering) {
  ScratchDir dir;
  fs::create_directory(dir / "ro");
  ASSERT_EQ(::chmod((dir / "ro").c_str(), 0555), 0);
  const Scene still = unrenderable_scene();
  const Scene movie = volren::parse_scene(
      R"({"image": {"width": 8, "height": 6}, "volumes": {"v": {"constant": 1.0}},
          "passes": [{"emission": "v", "absorption": "v"}],
          "animation": {"frames": 4}, "output": {"normalize": "sequence"}})",
      {});
  std::vector<std::pair<const Scene*, fs::path>> cases = {{&still, dir / "ro" / "a.png"},
                                                          {&still, dir / "ro" / "a.npy"},
                                                          {&movie, dir / "ro" / "f_%04d.png"}};
  if (MovieWriter::mp4_supported()) cases.push_back({&movie, dir / "ro" / "m.mp4"});
  for (const auto& [scene, target] : cases) {
    const pid_t pid = fork();
    if (pid == 0) {
      // Root may write anywhere: the child gives up its privileges first.
      if (::geteuid() == 0 && (::setgid(65534) != 0 || ::setuid(65534) != 0)) _exit(77);
      int code = 0;
      try {
        volren::Renderer r = cpu();
        volren::RenderFileOptions o;
        o.sequence.progress = [](const volren::SequenceProgress&) { _exit(3); };  // rendered
        (void)volren::render_file(r, *scene, target, o);
        code = 2;
      } catch (const Error& e) {
        code = e.category() == ErrorCategory::io && e.argument() == target.string() &&
                       contains(e.what(), "cannot write in directory")
                   ? 0
                   : 1;
      }
      _exit(code);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << target;
    if (WEXITSTATUS(status) == 77) GTEST_SKIP() << "cannot drop root privileges";
    EXPECT_EQ(WEXITSTATUS(status), 0)
        << target << ": 1 another error, 2 no error, 3 a frame was rendered";
  }
  ::chmod((dir / "ro").c_str(), 0755);
  EXPECT_TRUE(listing(dir / "ro").empty());
}

// ---- PNG sequences ----------------------------------------------------------------------------

/// An animated constant cube of `frames` frames, normalized per image.
Scene movie_scene(int frames, const std::string& output = R"({"normalize": "image"})") {
  return volren::parse_scene(
      R"({"image": {"width": 12, "height": 8}, "volumes": {"v": {"constant": 1.0}},
          "passes": [{"emission": "v", "absorption": "v"}],
          "animation": {"frames": )" +
          std::to_string(frames) + R"(, "rotate_per_frame": [0, 10, 0]}, "output": )" + output +
          "}",
      {});
}

/// Writes frames `first` .. `last - 1` of an "earlier sequence" f_NNNN.png holding kOld.
void earlier_sequence(const ScratchDir& dir, int first, int last) {
  for (int k = first; k < last; ++k) {
    dir.write(MovieWriter::sequence_path(dir / "f_%04d.png", k).filename().string(), kOld);
  }
}

/// Which of frames [0, n) of f_%04d.png are new PNGs ('n'), old files ('o') or missing ('-').
std::string frames_state(const ScratchDir& dir, int n) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    const fs::path p = MovieWriter::sequence_path(dir / "f_%04d.png", k);
    s += !fs::exists(p) ? '-' : ScratchDir::read(p) == kOld ? 'o' : is_png(p) ? 'n' : '?';
  }
  return s;
}

TEST(PngSequence, FramesAppearWhenTheSequenceIsClosed) {
  ScratchDir dir;
  earlier_sequence(dir, 0, 3);
  {
    MovieWriter movie(dir / "f_%04d.png", 12, 8, 24.0);
    for (int k = 0; k < 3; ++k) movie.add_frame(gradient_image(12, 8));
    EXPECT_EQ(movie.frames_written(), 3);  // waits until the workers have written them
    EXPECT_EQ(frames_state(dir, 3), "ooo");
    movie.close();
    EXPECT_EQ(frames_state(dir, 3), "nnn");
  }
  // A writer destroyed without close() (a render that failed) commits nothing.
  earlier_sequence(dir, 0, 3);
  {
    MovieWriter movie(dir / "f_%04d.png", 12, 8, 24.0);
    for (int k = 0; k < 2; ++k) movie.add_frame(gradient_image(12, 8));
    EXPECT_EQ(movie.frames_written(), 2);
  }
  EXPECT_EQ(frames_state(dir, 3), "ooo");
  EXPECT_EQ(listing(dir.path()).size(), 3u) << "a temporary was left";
}

TEST(PngSequence, ACancelledSequenceCommitsItsFramesAndRemovesTheEarlierOnesAfterThem) {
  for (const char* output : {R"({"normalize": "image"})", R"({"normalize": "sequence"})"}) {
    ScratchDir dir;
    earlier_sequence(dir, 0, 10);
    volren::Renderer r = cpu();
    volren::RenderFileOptions o;
    int done = 0;
    o.sequence.progress = [&](const volren::SequenceProgress& p) {
      done = p.done;
      EXPECT_EQ(frames_state(dir, 10), "oooooooooo") << "a frame appeared before the end";
    };
    o.sequence.cancelled = [&] { return done >= 2; };
    const volren::RenderFileReport rep =
        volren::render_file(r, movie_scene(6, output), dir / "f_%04d.png", o);
    EXPECT_TRUE(rep.sequence.cancelled) << output;
    EXPECT_EQ(rep.sequence.delivered, 2) << output;
    // Frames 0 and 1 are the new render's; the earlier sequence's 2..9 would have mixed with
    // them (2..5 are frames this render did not reach, 6..9 lie past its last frame).
    EXPECT_EQ(frames_state(dir, 10), "nn--------") << output;
    ASSERT_EQ(rep.removed.size(), 8u) << output;
    EXPECT_EQ(rep.removed.front(), dir / "f_0002.png");
    EXPECT_EQ(rep.removed.back(), dir / "f_0009.png");
    EXPECT_EQ(listing(dir.path()).size(), 2u) << output << ": a temporary was left";
  }
}

TEST(PngSequence, ASubrangeReplacesOnlyTheFramesItRenders) {
  ScratchDir dir;
  earlier_sequence(dir, 0, 10);
  volren::Renderer r = cpu();
  volren::RenderFileOptions o;
  o.sequence.first = 1;
  o.sequence.last = 3;
  auto rep = volren::render_file(r, movie_scene(6), dir / "f_%04d.png", o);
  EXPECT_EQ(frames_state(dir, 10), "onnooooooo");
  EXPECT_TRUE(rep.removed.empty());
  // To the scene's last frame: frames after it are an earlier, longer sequence's.
  o.sequence.first = 4;
  o.sequence.last = 6;
  rep = volren::render_file(r, movie_scene(6), dir / "f_%04d.png", o);
  EXPECT_EQ(frames_state(dir, 10), "onnonn----");
  EXPECT_EQ(rep.removed.size(), 4u);
  // Cancelled before its first frame: nothing is committed and nothing removed.
  earlier_sequence(dir, 0, 10);
  o.sequence.first = 0;
  o.sequence.last = -1;
  o.sequence.cancelled = [] { return true; };
  rep = volren::render_file(r, movie_scene(6), dir / "f_%04d.png", o);
  EXPECT_EQ(rep.sequence.delivered, 0);
  EXPECT_EQ(frames_state(dir, 10), "oooooooooo");
}

TEST(PngSequence, ASequenceThatFailsCommitsNothing) {
  ScratchDir dir;
  earlier_sequence(dir, 0, 6);
  volren::Renderer r = cpu();
  volren::RenderFileOptions o;
  o.sequence.progress = [](const volren::SequenceProgress& p) {
    if (p.done == 3) throw std::runtime_error("stop");
  };
  EXPECT_THROW((void)volren::render_file(r, movie_scene(6), dir / "f_%04d.png", o),
               std::runtime_error);
  EXPECT_EQ(frames_state(dir, 6), "oooooo");
  EXPECT_EQ(listing(dir.path()).size(), 6u) << "a temporary was left";
}

// ---- a movie's companion PNGs -----------------------------------------------------------------

TEST(Mp4Companions, TheyAreCommittedWithTheMovie) {
  if (!MovieWriter::mp4_supported()) GTEST_SKIP() << "no MP4 support in this build";
  const std::string output = R"({"normalize": "image", "png_frames": [1, 4]})";
  volren::Renderer r = cpu();
  {
    // Cancelled after 3 frames: the movie and frame 1's PNG are the new render's; frame 4's
    // PNG of the earlier render stays (this one never rendered frame 4).
    ScratchDir dir;
    for (const char* name : {"m.mp4", "m_0001.png", "m_0004.png"}) dir.write(name, kOld);
    volren::RenderFileOptions o;
    int done = 0;
    o.sequence.progress = [&](const volren::SequenceProgress& p) {
      done = p.done;
      EXPECT_EQ(ScratchDir::read(dir / "m_0001.png"), kOld) << "appeared before the movie";
    };
    o.sequence.cancelled = [&] { return done >= 3; };
    const auto rep = volren::render_file(r, movie_scene(6, output), dir / "m.mp4", o);
    EXPECT_EQ(rep.sequence.delivered, 3);
    EXPECT_NE(ScratchDir::read(dir / "m.mp4"), kOld);
    EXPECT_TRUE(is_png(dir / "m_0001.png"));
    EXPECT_EQ(ScratchDir::read(dir / "m_0004.png"), kOld);
    EXPECT_EQ(listing(dir.path()), (std::vector<std::string>{"m.mp4", "m_0001.png", "m_0004.png"}));
  }
  {
    // A render that fails commits neither the movie nor its PNGs.
    ScratchDir dir;
    for (const char* name : {"m.mp4", "m_0001.png", "m_0004.png"}) dir.write(name, kOld);
    volren::RenderFileOptions o;
    o.sequence.progress = [](const volren::SequenceProgress& p) {
      if (p.done == 3) throw std::runtime_error("stop");
    };
    EXPECT_THROW((void)volren::render_file(r, movie_scene(6, output), dir / "m.mp4", o),
                 std::runtime_error);
    for (const char* name : {"m.mp4", "m_0001.png", "m_0004.png"}) {
      EXPECT_EQ(ScratchDir::read(dir / name), kOld) << name;
    }
    EXPECT_EQ(listing(dir.path()).size(), 3u) << "a temporary was left";
  }
}

// ---- HDF5 -------------------------------------------------------------------------------------

TEST(Hdf5Write, AGroupIsNeverReplaced) {
  if (!volren::have_hdf5()) GTEST_SKIP() << "no HDF5 in this build";
  ScratchDir dir;
  const fs::path file = dir / "g.h5";
  volren::write_hdf5(file, {{"/g/a", small_volume(1.0f), std::nullopt},
                            {"/g/b", small_volume(2.0f), std::nullopt}});
  for (const auto existing : {volren::Hdf5Existing::write_into, volren::Hdf5Existing::replace}) {
    try {
      volren::write_hdf5(file, "/g", small_volume(), nullptr, existing);
      ADD_FAILURE() << "the group was replaced";
    } catch (const Error& e) {
      EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
      EXPECT_EQ(e.argument(), file.string());
      EXPECT_TRUE(contains(e.what(), "\"/g\" is a group")) << e.what();
    }
  }
  EXPECT_EQ(volren::list_hdf5_datasets(file), (std::vector<std::string>{"/g/a", "/g/b"}));
  EXPECT_FLOAT_EQ(volren::read_hdf5(file, "/g/b").volume.at(0, 0, 0), 2.0f);
}

TEST(Hdf5Write, ValuesGoIntoADatasetOfTheSameShapeAndAnotherShapeNeedsReplace) {
  if (!volren::have_hdf5()) GTEST_SKIP() << "no HDF5 in this build";
  ScratchDir dir;
  const fs::path file = dir / "v.h5";
  const volren::Vec3 spacing{1.0f, 2.0f, 3.0f};
  volren::write_hdf5(file, "/v", small_volume(1.0f), &spacing);
  // Same shape and type: the values change, the attribute written before stays.
  volren::write_hdf5(file, "/v", small_volume(5.0f));
  volren::LoadedVolume lv = volren::read_hdf5(file, "/v");
  EXPECT_FLOAT_EQ(lv.volume.at(1, 1, 1), 5.0f);
  EXPECT_EQ(volren::read_hdf5_attribute(file, "/v", "element_size_um"),
            (std::vector<double>{3.0, 2.0, 1.0}));
  // Another shape: refused unless replace is asked for.
  try {
    volren::write_hdf5(file, "/v", small_volume(7.0f, {5, 5, 5}));
    ADD_FAILURE() << "a dataset of another shape was replaced";
  } catch (const Error& e) {
    EXPECT_EQ(e.category(), ErrorCategory::invalid_argument);
    EXPECT_TRUE(contains(e.what(), "\"/v\"")) << e.what();
  }
  EXPECT_EQ(volren::read_hdf5(file, "/v").volume.dims(), (volren::Dims{4, 3, 2}));
  volren::write_hdf5(file, "/v", small_volume(7.0f, {5, 5, 5}), nullptr,
                     volren::Hdf5Existing::replace);
  lv = volren::read_hdf5(file, "/v");
  EXPECT_EQ(lv.volume.dims(), (volren::Dims{5, 5, 5}));
  EXPECT_FLOAT_EQ(lv.volume.at(4, 4, 4), 7.0f);
}

}  // namespace
