// `volren render` (see render_command.hpp): argument handling, the progress bar and signals over
// the library's SceneFile and render_file (volren/frames.hpp), which own variants, animation,
// stereo, sequence normalization and the writers.
#include "render_command.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>

#include "terminal.hpp"
#include "volren/error.hpp"
#include "volren/frames.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace volren_cli {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;

struct RenderCommand::Args {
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

namespace {

constexpr int kIntMax = std::numeric_limits<int>::max();

/// [first, last) from "A:B", "A:", ":B" or "A" (one frame), within [0, frames).
std::pair<int, int> frame_range(const std::string& text, int frames) {
  const auto bad = [&](const std::string& why) {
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
  const int a = parse(text.substr(0, colon), 0);
  const int b = colon == std::string::npos ? a + 1 : parse(text.substr(colon + 1), frames);
  if (!(a < b) || b > frames) throw bad("empty or out of range");
  return {a, b};
}

/// The library names its arguments ("output", "frames"); here they are flags ("--output").
template <class F>
auto with_flag_names(F&& call) {
  try {
    return call();
  } catch (const Error& e) {
    for (const char* name : {"output", "frames", "frame", "threads"}) {
      if (e.argument() == name) throw Error(e.category(), std::string("--") + name, e.rule());
    }
    throw;
  }
}

/// "removed 10 frames of an earlier sequence (f_0030.png to f_0039.png)".
std::string removed_text(const volren::RenderFileReport& r) {
  const std::size_t n = r.removed.size();
  return "removed " + std::to_string(n) + (n == 1 ? " frame" : " frames") +
         " of an earlier sequence (" + r.removed.front().filename().string() +
         (n > 1 ? " to " + r.removed.back().filename().string() : "") + ")";
}

/// What an interrupted movie kept: "K of N frames written to OUT (f_0000.png to f_0011.png)".
std::string kept_text(const volren::RenderFileReport& r, const fs::path& out) {
  const volren::SequenceReport& s = r.sequence;
  const int k = s.delivered;
  std::string text = std::to_string(k) + " of " + std::to_string(s.last - s.first) +
                     " frames written to " + out.string();
  if (r.kind == volren::OutputKind::png_sequence && k > 0) {
    text += " (" + volren::MovieWriter::sequence_path(out, s.first).filename().string();
    if (k > 1) {
      text += " to " + volren::MovieWriter::sequence_path(out, s.first + k - 1).filename().string();
    }
    text += ")";
  }
  if (s.sequence_normalized) {
    text += k > 0 ? "; normalized over the " + std::to_string(s.range_frames) +
                        " frames rendered before the interrupt"
                  : "; the sequence range was not complete, so no frame was finished";
  }
  if (!r.removed.empty()) text += "; " + removed_text(r);
  return text;
}

void print_verbose(const volren::Renderer& renderer, const volren::Scene& scene,
                   const volren::RenderFileReport& r) {
  std::cerr << "volren: backend " << volren::to_string(renderer.backend()) << " on "
            << renderer.device_name() << "\n";
  const std::string passes = std::to_string(scene.passes.size()) +
                             (scene.passes.size() == 1 ? " pass" : " passes") +
                             (scene.stereo ? ", stereo" : "");
  if (r.kind == volren::OutputKind::npy || r.kind == volren::OutputKind::png) {
    std::cerr << "volren: image " << volren::frame_width(scene) << "x" << scene.height << ", "
              << passes << "\nvolren: render time " << r.seconds << " s\n";
  } else {
    const volren::SequenceReport& s = r.sequence;
    const int count = s.last - s.first;
    std::cerr << "volren: " << count << " frames " << s.first << ".." << s.last - 1 << " of "
              << r.total_frames << ", " << volren::frame_width(scene) << "x" << scene.height << ", "
              << passes << "\n"
              << "volren: render time " << s.seconds << " s (" << s.seconds / count
              << " s per frame)\n";
    if (s.sequence_normalized && s.strategy == volren::SequenceStrategy::in_memory) {
      std::cerr << "volren: rendering frames " << s.render_seconds << " s, finishing and writing "
                << s.seconds - s.render_seconds << " s\n";
    }
    std::cerr << "volren: encoder " << r.encoder << ", " << r.encoded_width << "x"
              << r.encoded_height << " at " << r.fps << " fps\n";
    if (s.sequence_normalized) {
      std::cerr << "volren: sequence range [" << s.range.min << ", " << s.range.max << "]"
                << (s.strategy == volren::SequenceStrategy::render_twice
                        ? " (frames rendered twice)"
                        : "")
                << "\n";
    }
  }
  for (const fs::path& p : r.written) std::cerr << "volren: wrote " << p.string() << "\n";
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
  command_
      ->add_option("--threads", a.threads,
                   "CPU worker threads (0 = all hardware threads); at most 4 x the hardware "
                   "threads, within [64, 1024] (" +
                       std::to_string(volren::max_cpu_threads()) + " here)")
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
  const volren::OutputKind kind = with_flag_names([&] { return volren::output_kind(out); });
  const bool movie = kind == volren::OutputKind::mp4 || kind == volren::OutputKind::png_sequence;
  if (!args.frames.empty() && !movie) {
    throw Error(ErrorCategory::invalid_argument, "--frames",
                "selects movie frames; for one frame of an image output use --frame N");
  }
  const auto note = [&](const std::string& text) {
    if (!args.quiet) std::cerr << "volren: note: " << text << "\n";
  };

  const volren::SceneFile file = volren::SceneFile::load(args.scene);
  volren::RendererOptions options;
  options.backend =
      args.backend.empty() ? file.backend() : volren::parse_backend(args.backend, "--backend");
  options.threads = args.threads;
  options.device = args.device;
  volren::Renderer renderer = with_flag_names([&] { return volren::Renderer(options); });
  renderer.set_warning_handler(
      [](const volren::Warning& w) { std::cerr << "volren: warning: " << w.message << "\n"; });

  const std::string variant =
      args.variant.empty() ? file.default_variant(renderer.backend()) : args.variant;
  if (!args.variant.empty() && args.variant != "none" && !file.has_variant(args.variant)) {
    std::string names;
    for (const std::string& n : file.variant_names()) names += (names.empty() ? "" : ", ") + n;
    throw Error(ErrorCategory::invalid_argument, "--variant",
                "the scene has no variant \"" + args.variant +
                    "\" (it has: " + (names.empty() ? "none" : names) + ")");
  }
  volren::Scene scene = with_flag_names([&] { return file.scene(variant); });
  if (!variant.empty() && variant != "none") note("using the scene's variant \"" + variant + "\"");
  for (const std::string& w : scene.warnings) std::cerr << "volren: warning: " << w << "\n";
  if (args.width) scene.width = *args.width;
  if (args.height) scene.height = *args.height;

  volren::RenderFileOptions render;
  render.frame = args.frame.value_or(0);
  if (!args.frames.empty() && scene.animation) {
    std::tie(render.sequence.first, render.sequence.last) =
        frame_range(args.frames, scene.animation->frames);
  }
  render.sequence.note = note;
  ProgressBar bar(!args.quiet && ::isatty(STDERR_FILENO) == 1);
  render.sequence.progress = [&](const volren::SequenceProgress& p) { bar.show(p); };
  render.sequence.cancelled = [] { return SignalHandlers::received() != 0; };

  volren::RenderFileReport report;
  {
    std::optional<SignalHandlers> handlers;  // a still renders to the end; a movie stops early
    if (movie) handlers.emplace();
    report = with_flag_names([&] { return volren::render_file(renderer, scene, out, render); });
  }
  bar.finish();
  if (report.sequence.cancelled) {
    std::cerr << "volren: interrupted: " << kept_text(report, out) << "\n";
    // As shells report a signal: 130 INT, 143 TERM, 129 HUP.
    return 128 + SignalHandlers::received();
  }
  if (!report.removed.empty()) note(removed_text(report));
  if (args.verbose) print_verbose(renderer, scene, report);
  return 0;
}

}  // namespace volren_cli
