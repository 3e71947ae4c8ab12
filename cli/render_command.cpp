// `volren render` (see render_command.hpp): a thin layer over load/parse_scene, Renderer,
// render_stereo, animate_passes/animate_camera, finish_frame and MovieWriter.
//
// Sequence normalization needs the min and max over all frames before the first frame can be
// written. Frames are kept in memory as float RGB (alpha is not needed for display) when that
// fits in half of the host-memory budget volren has left (volren/limits.hpp; 240 frames of
// 800 x 500 are 1.15 GB); otherwise every frame is rendered twice, once for the range and once
// to write it, which costs time but no memory.
#include "render_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <future>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "volren/animation.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/stereo.hpp"

namespace volren_cli {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;

namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string backend;
  int threads = 0;
  int device = 0;
  std::optional<int> width;
  std::optional<int> height;
  bool verbose = false;
  bool quiet = false;
  std::string frames;  ///< "A:B", half-open, 0-based
  std::optional<int> frame;
  std::string variant;
};

}  // namespace

struct RenderCommand::Args : RenderArgs {};

namespace {

constexpr int kIntMax = std::numeric_limits<int>::max();

enum class OutputKind { npy, png, mp4, png_sequence };

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

OutputKind output_kind(const fs::path& out) {
  if (volren::MovieWriter::is_sequence_pattern(out)) {
    if (lower(out.extension().string()) != ".png") {
      throw Error(
          ErrorCategory::invalid_argument, "--output",
          "a numbered frame sequence must be PNG (e.g. frames_%04d.png), got " + out.string());
    }
    return OutputKind::png_sequence;
  }
  const std::string ext = lower(out.extension().string());
  if (ext == ".npy") return OutputKind::npy;
  if (ext == ".png") return OutputKind::png;
  if (ext == ".mp4") {
    if (!volren::MovieWriter::mp4_supported()) {
      throw Error(ErrorCategory::unsupported, "--output",
                  "this build of volren has no MP4 support (libav was not found when it was "
                  "configured); write a PNG sequence such as frames_%04d.png instead");
    }
    return OutputKind::mp4;
  }
  throw Error(ErrorCategory::invalid_argument, "--output",
              "unsupported extension \"" + out.extension().string() + "\" of " + out.string() +
                  "; expected .npy (float32 H x W x 4), .png, .mp4 (animated scenes) or a PNG "
                  "pattern such as frames_%04d.png (animated scenes)");
}

void print_warnings(volren::Renderer& renderer) {
  for (const volren::Warning& w : renderer.take_warnings()) {
    std::cerr << "volren: warning: " << w.message << "\n";
  }
}

/// [first, last) from "A:B", "A:", ":B" or "A" (one frame), within [0, frames).
std::pair<int, int> frame_range(const std::string& text, int frames) {
  if (text.empty()) return {0, frames};
  const auto bad = [&](const std::string& why) -> Error {
    return Error(ErrorCategory::invalid_argument, "--frames",
                 why + " (expected A:B with 0 <= A < B <= " + std::to_string(frames) +
                     ", frames 0-based, B excluded), got \"" + text + "\"");
  };
  const auto parse = [&](const std::string& s, int fallback) {
    if (s.empty()) return fallback;
    std::size_t used = 0;
    long v = 0;
    try {
      v = std::stol(s, &used);
    } catch (const std::exception&) {
      throw bad("not a number");
    }
    if (used != s.size() || v < 0 || v > frames) throw bad("out of range");
    return static_cast<int>(v);
  };
  const std::size_t colon = text.find(':');
  int a = 0, b = 0;
  if (colon == std::string::npos) {
    a = parse(text, 0);
    b = a + 1;
  } else {
    a = parse(text.substr(0, colon), 0);
    b = parse(text.substr(colon + 1), frames);
  }
  if (!(a < b) || b > frames) throw bad("empty or out of range");
  return {a, b};
}

// --- progress bar ---

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int signal) {
  g_interrupted = 1;
  std::signal(signal, SIG_DFL);  // a second Ctrl-C ends the process at once
}

/// Installs on_interrupt for SIGINT and SIGTERM while a movie is written; restores the default
/// handlers however the movie ends (an error leaves no handler behind that swallows Ctrl-C).
class InterruptHandlers {
 public:
  InterruptHandlers() {
    g_interrupted = 0;
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptHandlers() {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  }
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;
};

/// The error that ends an interrupted movie: how many of the `total` frames are in `out` and
/// under which names. An MP4 is encoded to a temporary that the writer removes when it is
/// destroyed unclosed, so none of its frames reach `out` (an existing file there is kept).
Error interrupted_error(const volren::MovieWriter& writer, int total, const fs::path& out,
                        int first_number) {
  const int written = writer.frames_written();
  std::string rule;
  if (volren::MovieWriter::is_sequence_pattern(out)) {
    rule = std::to_string(written) + " of " + std::to_string(total) + " frames written to " +
           out.string();
    if (written > 0) {
      rule += " (" + volren::MovieWriter::sequence_path(out, first_number).filename().string();
      if (written > 1) {
        rule +=
            " to " +
            volren::MovieWriter::sequence_path(out, first_number + written - 1).filename().string();
      }
      rule += ")";
    }
  } else {
    rule = "0 of " + std::to_string(total) + " frames written to " + out.string() + " (" +
           std::to_string(written) + " encoded; the incomplete movie was removed)";
  }
  return Error(ErrorCategory::io, "interrupted", rule);
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  }
  return buf;
}

/// "volren: [#####.....] 120/240 frames  2.4 fps  ETA 0:50" on one terminal line.
class Progress {
 public:
  Progress(int total, bool enabled) : total_(total), enabled_(enabled) {}
  ~Progress() { finish(); }

  /// Ends the bar's line (once), so that later output starts on a line of its own.
  void finish() {
    if (drawn_) std::cerr << "\n";
    drawn_ = false;
  }

  void step(const char* phase) {
    ++done_;
    if (!enabled_) return;
    const double elapsed = seconds();
    const double fps = elapsed > 0.0 ? done_ / elapsed : 0.0;
    const double eta = fps > 0.0 ? (total_ - done_) / fps : 0.0;
    constexpr int kBar = 30;
    const int filled = static_cast<int>(static_cast<long long>(kBar) * done_ / total_);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.append(static_cast<std::size_t>(kBar - filled), '.');
    char line[200];
    std::snprintf(line, sizeof line, "\rvolren: %s [%s] %d/%d frames  %.2f fps  ETA %s  ", phase,
                  bar.c_str(), done_, total_, fps, clock_text(eta).c_str());
    std::cerr << line << std::flush;
    drawn_ = true;
  }

  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  int total_;
  int done_ = 0;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// --- rendering ---

struct Job {
  const RenderArgs& args;
  volren::Scene scene;
  volren::Renderer* renderer = nullptr;
  bool chatty = false;  ///< notes and the progress bar (not --quiet)
};

int frame_width(const volren::Scene& scene) {
  return scene.stereo && scene.stereo->mode == volren::StereoMode::side_by_side ? 2 * scene.width
                                                                                : scene.width;
}

/// Renders frame `frame` of the job's scene into `image`, reusing its storage when the size
/// matches (a movie renders every frame into one image: no fresh 6 MB allocation per frame).
void render_frame_into(const Job& job, int frame, volren::Image& image) {
  const volren::Scene& s = job.scene;
  std::vector<volren::Pass> animated;
  std::span<const volren::Pass> passes = s.passes;
  volren::Camera camera = s.camera;
  if (s.animation) {
    animated = volren::animate_passes(s.passes, *s.animation, frame);
    passes = animated;
    camera = volren::animate_camera(s.camera, *s.animation, frame);
  }
  try {
    if (s.stereo) {
      image = volren::render_stereo(*job.renderer, passes, camera, s.width, s.height, *s.stereo);
    } else {
      job.renderer->render_into(passes, camera, s.width, s.height, image);
    }
  } catch (const Error& e) {
    print_warnings(*job.renderer);
    if (!s.animation) throw;
    throw Error(e.category(), "frame " + std::to_string(frame), e.what());
  }
  print_warnings(*job.renderer);
}

volren::Image render_frame(const Job& job, int frame) {
  volren::Image image;
  render_frame_into(job, frame, image);
  return image;
}

fs::path png_frame_path(const fs::path& movie, int frame) {
  char digits[16];
  std::snprintf(digits, sizeof digits, "%04d", frame);
  return movie.parent_path() / (movie.stem().string() + "_" + digits + ".png");
}

/// Writes frame `f`, already finished (finish_frame), to the movie and, when asked, as a PNG of
/// its own.
void write_finished(const Job& job, volren::MovieWriter& writer, const volren::Image& finished,
                    int f, const fs::path& out, bool is_mp4, std::vector<fs::path>& pngs) {
  writer.add_frame(finished);
  const auto& wanted = job.scene.output.png_frames;
  if (is_mp4 && std::find(wanted.begin(), wanted.end(), f) != wanted.end()) {
    pngs.push_back(png_frame_path(out, f));
    volren::write_display_png(pngs.back(), finished);
  }
}

/// Writes frame `f` (as rendered) to the movie and, when asked, as a PNG of its own.
void emit(const Job& job, volren::MovieWriter& writer, const volren::Image& rendered, int f,
          const volren::ColorRange& range, const fs::path& out, bool is_mp4,
          std::vector<fs::path>& pngs) {
  write_finished(job, writer, volren::finish_frame(rendered, job.scene.output, range), f, out,
                 is_mp4, pngs);
}

int render_movie(const Job& job, const fs::path& out, OutputKind kind) {
  const volren::Scene& s = job.scene;
  const volren::Animation& anim = *s.animation;
  const auto [first, last] = frame_range(job.args.frames, anim.frames);
  const int count = last - first;
  const int w = frame_width(s);
  const int h = s.height;
  volren::MovieOptions movie;
  movie.fps = s.output.fps.value_or(anim.fps);
  movie.first_number = first;

  const bool sequence = s.output.normalize == volren::Normalization::sequence;
  const std::size_t frame_floats = static_cast<std::size_t>(w) * h * 3;
  bool in_memory = false;
  if (sequence) {
    const std::size_t limit = volren::max_host_bytes();
    const std::size_t used = volren::host_bytes_in_use();
    const std::size_t budget = limit > used ? (limit - used) / 2 : 0;
    in_memory = frame_floats * sizeof(float) <= budget / static_cast<std::size_t>(count);
    if (!in_memory && job.chatty) {
      std::cerr << "volren: note: " << count << " frames of " << w << "x" << h
                << " do not fit in memory for sequence normalization; rendering each twice\n";
    }
  }

  volren::MovieWriter writer(out, w, h, movie);
  if (job.chatty && kind == OutputKind::mp4 && writer.encoder() == "mpeg4") {
    std::cerr << "volren: note: no H.264 encoder in this libavcodec; writing MPEG-4 Part 2\n";
  }
  const InterruptHandlers interrupt_handlers;
  // movie.first_number, not `first`: clang before 16 cannot capture a structured binding.
  const auto check_interrupted = [&] {
    if (g_interrupted) throw interrupted_error(writer, count, out, movie.first_number);
  };

  const bool is_mp4 = kind == OutputKind::mp4;
  std::vector<fs::path> pngs;
  Progress progress(sequence && !in_memory ? 2 * count : count,
                    job.chatty && ::isatty(STDERR_FILENO) == 1);
  volren::ColorRange range;
  double rendered_at = -1.0;  // seconds into the run when every frame was rendered (in memory)
  if (!sequence) {
    for (int f = first; f < last; ++f) {
      check_interrupted();
      emit(job, writer, render_frame(job, f), f, range, out, is_mp4, pngs);
      progress.step("rendering");
    }
  } else if (in_memory) {
    std::vector<float> rgb;
    volren::check_host_allocation(frame_floats * static_cast<std::size_t>(count), sizeof(float),
                                  "frames");
    rgb.resize(frame_floats * static_cast<std::size_t>(count));
    volren::Image img;
    for (int f = first; f < last; ++f) {
      check_interrupted();
      render_frame_into(job, f, img);
      range.extend(img, "frame");
      float* dst = rgb.data() + frame_floats * static_cast<std::size_t>(f - first);
      for (std::size_t p = 0; p < frame_floats / 3; ++p) {
        std::copy_n(img.rgba.data() + 4 * p, 3, dst + 3 * p);
      }
      progress.step("rendering");
    }
    rendered_at = progress.seconds();
    // Frames are finished (normalize, gamma, complement: several milliseconds each) a batch
    // at a time on all cores, then written in order. A batch holds at most 256 MB of frames.
    const std::size_t frame_bytes = static_cast<std::size_t>(w) * h * 4 * sizeof(float);
    const std::size_t by_memory = std::max<std::size_t>(1, (std::size_t{256} << 20) / frame_bytes);
    const std::size_t cores = std::clamp(std::thread::hardware_concurrency(), 1u, 16u);
    const int batch = static_cast<int>(std::min(by_memory, cores));
    std::vector<volren::Image> finished(static_cast<std::size_t>(batch));
    for (int b = first; b < last; b += batch) {
      check_interrupted();
      const int n = std::min(batch, last - b);
      std::vector<std::future<void>> work;
      for (int k = 0; k < n; ++k) {
        // (src is computed here: clang before 16 cannot capture the structured binding `first`.)
        const float* src = rgb.data() + frame_floats * static_cast<std::size_t>(b + k - first);
        work.push_back(std::async(std::launch::async, [&, k, src] {
          volren::Image img(w, h);
          for (std::size_t p = 0; p < frame_floats / 3; ++p) {
            std::copy_n(src + 3 * p, 3, img.rgba.data() + 4 * p);
          }
          finished[static_cast<std::size_t>(k)] =
              volren::finish_frame(std::move(img), job.scene.output, range);
        }));
      }
      for (std::future<void>& done : work) done.get();  // rethrows a frame's error
      for (int k = 0; k < n; ++k) {
        check_interrupted();
        write_finished(job, writer, finished[static_cast<std::size_t>(k)], b + k, out, is_mp4,
                       pngs);
      }
    }
  } else {
    volren::Image img;
    for (int f = first; f < last; ++f) {
      check_interrupted();
      render_frame_into(job, f, img);
      range.extend(img, "frame");
      progress.step("pass 1/2");
    }
    for (int f = first; f < last; ++f) {
      check_interrupted();
      emit(job, writer, render_frame(job, f), f, range, out, is_mp4, pngs);
      progress.step("pass 2/2");
    }
  }
  writer.close();
  const double seconds = progress.seconds();
  progress.finish();

  if (job.args.verbose) {
    std::cerr << "volren: backend " << volren::to_string(job.renderer->backend()) << " on "
              << job.renderer->device_name() << "\n"
              << "volren: " << count << " frames " << first << ".." << last - 1 << " of "
              << anim.frames << ", " << w << "x" << h << ", " << s.passes.size()
              << (s.passes.size() == 1 ? " pass" : " passes") << (s.stereo ? ", stereo" : "")
              << "\n"
              << "volren: render time " << seconds << " s (" << seconds / count
              << " s per frame)\n";
    if (rendered_at >= 0.0) {
      std::cerr << "volren: rendering frames " << rendered_at << " s, finishing and writing "
                << seconds - rendered_at << " s\n";
    }
    std::cerr << "volren: encoder " << writer.encoder() << ", " << writer.encoded_width() << "x"
              << writer.encoded_height() << " at " << movie.fps << " fps\n";
    if (sequence) {
      std::cerr << "volren: sequence range [" << range.min << ", " << range.max << "]"
                << (in_memory ? "" : " (frames rendered twice)") << "\n";
    }
    std::cerr << "volren: wrote " << out.string() << "\n";
    for (const fs::path& p : pngs) std::cerr << "volren: wrote " << p.string() << "\n";
  }
  return 0;
}

int render_still(const Job& job, const fs::path& out, OutputKind kind) {
  const volren::Scene& s = job.scene;
  int frame = 0;
  if (job.args.frame) {
    if (!s.animation) {
      throw Error(ErrorCategory::invalid_argument, "--frame",
                  "the scene has no \"animation\" to pick a frame from");
    }
    if (*job.args.frame >= s.animation->frames) {
      throw Error(ErrorCategory::invalid_argument, "--frame",
                  "must be < animation.frames (" + std::to_string(s.animation->frames) + "), got " +
                      std::to_string(*job.args.frame));
    }
    frame = *job.args.frame;
  }
  const auto start = std::chrono::steady_clock::now();
  const volren::Image image = render_frame(job, frame);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (kind == OutputKind::npy) {
    volren::write_npy(out, image);  // linear and unprocessed: "output" is for display
  } else {
    volren::OutputOptions options = s.output;
    if (options.normalize == volren::Normalization::sequence) {
      if (job.chatty) {
        std::cerr << "volren: note: one frame is normalized by its own range; sequence "
                     "normalization applies to movies (output.png_frames)\n";
      }
      options.normalize = volren::Normalization::image;
    }
    volren::write_display_png(out, volren::finish_frame(image, options));
  }

  if (job.args.verbose) {
    std::cerr << "volren: backend " << volren::to_string(job.renderer->backend()) << " on "
              << job.renderer->device_name() << "\n"
              << "volren: image " << image.width << "x" << image.height << ", " << s.passes.size()
              << (s.passes.size() == 1 ? " pass" : " passes") << (s.stereo ? ", stereo" : "")
              << "\n"
              << "volren: render time " << seconds << " s\n"
              << "volren: wrote " << out.string() << "\n";
  }
  return 0;
}

}  // namespace

RenderCommand::RenderCommand(CLI::App& app) : args_(std::make_unique<Args>()) {
  Args& a = *args_;
  command_ = app.add_subcommand(
      "render",
      "Render a JSON scene file (SPEC §14): an image, or a movie when the scene is animated "
      "(docs/animation.md)");
  command_->add_option("scene", a.scene, "Scene file (JSON)")->required();
  command_
      ->add_option("-o,--output", a.output,
                   "Output: .npy (float32 H x W x 4, RGBA, linear), .png (8-bit RGB after the "
                   "scene's \"output\" options; normalized by default); for animated scenes "
                   ".mp4 (H.264) or a PNG pattern such as frames_%04d.png")
      ->required();
  command_->add_option("--backend", a.backend, "auto | cpu | cuda; overrides the scene's backend")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  command_->add_option("--threads", a.threads, "CPU worker threads (0 = all hardware threads)")
      ->check(CLI::Range(0, kIntMax));
  command_->add_option("--device", a.device, "CUDA device ordinal")->check(CLI::Range(0, kIntMax));
  command_->add_option("--width", a.width, "Image width in pixels (overrides the scene)")
      ->check(CLI::Range(1, kIntMax));
  command_->add_option("--height", a.height, "Image height in pixels (overrides the scene)")
      ->check(CLI::Range(1, kIntMax));
  command_->add_option("--frames", a.frames,
                       "Animated scenes: render frames A:B only (0-based, B excluded; A: and :B "
                       "allowed)");
  command_
      ->add_option("--frame", a.frame,
                   "Animated scenes with an image output: the frame to render (default 0)")
      ->check(CLI::Range(0, kIntMax));
  command_->add_option("--variant", a.variant,
                       "Apply the scene's \"variants\".NAME (a JSON merge patch) before parsing; "
                       "default: \"cuda\" when rendering on CUDA and the scene has it; \"none\" "
                       "applies none");
  command_->add_flag("-v,--verbose", a.verbose,
                     "Print backend, device, image size and render time to stderr");
  command_->add_flag("-q,--quiet", a.quiet,
                     "No progress bar or notes (warnings and errors are still printed)");
}

RenderCommand::~RenderCommand() = default;

bool RenderCommand::selected() const { return command_->parsed(); }

int RenderCommand::run() const {
  const Args& args = *args_;
  const fs::path out = args.output;
  // Checked before the (possibly long) render; the writers still report anything else.
  const OutputKind kind = output_kind(out);
  const fs::path out_dir = out.parent_path();
  std::error_code ec;
  if (!out_dir.empty() && !fs::is_directory(out_dir, ec)) {
    throw Error(ErrorCategory::io, out.string(),
                "cannot write: directory " + out_dir.string() + " does not exist");
  }

  const fs::path scene_path = args.scene;
  std::string text = volren::read_text_file(scene_path);
  // Variants are chosen by the backend, so with variants the renderer comes first; a scene
  // that does not parse as JSON goes straight to parse_scene, which reports where.
  nlohmann::json root = nlohmann::json::parse(text, nullptr, false);
  const nlohmann::json* variants = nullptr;
  if (root.is_object() && root.contains("variants") && root["variants"].is_object()) {
    variants = &root["variants"];
  }

  volren::RendererOptions options;
  if (!args.backend.empty()) {
    options.backend = volren::parse_backend(args.backend, "--backend");
  } else if (root.is_object() && root.contains("backend") && root["backend"].is_string()) {
    try {
      options.backend = volren::parse_backend(root["backend"].get<std::string>());
    } catch (const Error&) {
      // parse_scene reports it with the key path.
    }
  }
  options.threads = args.threads;
  options.device = args.device;
  volren::Renderer renderer(options);

  std::string variant = args.variant;
  if (!root.is_object()) {
    variant = "none";  // not a JSON object: parse_scene says where it breaks
  } else if (variant.empty()) {
    variant = renderer.backend() == volren::Backend::cuda && variants != nullptr &&
                      variants->contains("cuda")
                  ? "cuda"
                  : "none";
  } else if (variant != "none" && (variants == nullptr || !variants->contains(variant))) {
    std::string names;
    if (variants != nullptr) {
      for (const auto& item : variants->items()) names += (names.empty() ? "" : ", ") + item.key();
    }
    throw Error(ErrorCategory::invalid_argument, "--variant",
                "the scene has no variant \"" + variant +
                    "\" (it has: " + (names.empty() ? std::string("none") : names) + ")");
  }
  if (variant != "none") {
    const nlohmann::json patch = (*variants)[variant];
    root.merge_patch(patch);
    text = root.dump();
    if (!args.quiet) std::cerr << "volren: note: using the scene's variant \"" << variant << "\"\n";
  }

  Job job{args, {}, &renderer, !args.quiet};
  try {
    job.scene = volren::parse_scene(text, scene_path.parent_path());
  } catch (const Error& e) {
    // Name the file as well as the key path inside it.
    throw Error(e.category(), args.scene, e.what());
  }
  for (const std::string& w : job.scene.warnings) std::cerr << "volren: warning: " << w << "\n";
  if (args.width) job.scene.width = *args.width;
  if (args.height) job.scene.height = *args.height;

  const bool movie = kind == OutputKind::mp4 || kind == OutputKind::png_sequence;
  if (movie && !job.scene.animation) {
    throw Error(ErrorCategory::invalid_argument, "--output",
                out.string() +
                    " is a movie but the scene has no \"animation\" "
                    "(docs/animation.md); use .png or .npy");
  }
  if (!args.frames.empty() && !movie) {
    throw Error(ErrorCategory::invalid_argument, "--frames",
                "selects movie frames; for one frame of an image output use --frame N");
  }
  return movie ? render_movie(job, out, kind) : render_still(job, out, kind);
}

}  // namespace volren_cli
