// `volren render` (see render_command.hpp): argument handling, the progress bar and signals over
// the library's SceneFile and render_file (volren/frames.hpp), which own variants, animation,
// stereo, sequence normalization and the writers.
#include "render_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "terminal.hpp"
#include "volren/clipping.hpp"
#include "volren/error.hpp"
#include "volren/interpolation.hpp"
#include "volren/frames.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"
#include "volren/shading.hpp"

namespace volren_cli {

namespace fs = std::filesystem;
using volren::Error;
using volren::ErrorCategory;

struct RenderCommand::Args {
  std::string scene;
  std::string output;
  std::string backend;
  std::string combine;
  int threads = 0;
  int device = 0;
  std::optional<int> width;
  std::optional<int> height;
  std::string view;
  std::vector<std::string> colormaps;
  std::optional<double> azimuth;
  std::optional<double> elevation;
  std::optional<float> distance;
  std::vector<float> eye;
  std::vector<float> up;
  bool verbose = false;
  bool quiet = false;
  std::string frames;  ///< "A:B", half-open, 0-based
  std::optional<int> frame;
  std::string variant;
  std::vector<std::array<float, 4>> clip_planes;  ///< one per --clip-plane
  std::vector<std::array<float, 6>> clip_boxes;   ///< one per --clip-box
  std::string clip_units = "box";
  std::string mode;  ///< --mode: every pass's rendering mode
  std::optional<float> iso_level;
  std::string interpolation;  ///< --interpolation: every pass's interpolation
  std::string shading;           ///< --shading: every pass's shading model
  std::vector<float> headlight;  ///< --headlight R G B: every pass's headlight colour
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
    for (const char* name :
         {"output", "frames", "frame", "threads", "azimuth", "elevation", "eye", "up"}) {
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

/// --mode and --iso-level replace every pass's rendering mode and isosurface level
/// (docs/modes.md).
template <class Args>
void apply_mode_flags(const Args& args, volren::Scene& scene) {
  std::optional<volren::RenderMode> mode;
  if (!args.mode.empty()) mode = volren::parse_render_mode(args.mode, "--mode");
  if (args.iso_level && !std::isfinite(*args.iso_level)) {
    throw Error(ErrorCategory::invalid_argument, "--iso-level",
                "must be finite, got " + std::to_string(*args.iso_level));
  }
  for (volren::Pass& pass : scene.passes) {
    if (mode) pass.mode = *mode;
    if (args.iso_level) pass.iso_level = *args.iso_level;
  }
}

/// --interpolation replaces every pass's interpolation (docs/interpolation.md).
template <class Args>
void apply_interpolation_flag(const Args& args, volren::Scene& scene) {
  if (args.interpolation.empty()) return;
  const volren::Interpolation interpolation =
      volren::parse_interpolation(args.interpolation, "--interpolation");
  for (volren::Pass& pass : scene.passes) pass.interpolation = interpolation;
}

/// --shading and --headlight replace every pass's shading model and headlight
/// (docs/shading.md); the library checks the headlight's colour.
template <class Args>
void apply_shading_flags(const Args& args, volren::Scene& scene) {
  std::optional<volren::ShadingModel> model;
  if (!args.shading.empty()) model = volren::parse_shading_model(args.shading, "--shading");
  for (volren::Pass& pass : scene.passes) {
    if (model) pass.shading.model = *model;
    if (args.headlight.size() == 3) {
      pass.shading.headlight =
          volren::Vec3{args.headlight[0], args.headlight[1], args.headlight[2]};
      try {
        volren::validate_shading(pass.shading, "shading");
      } catch (const Error& e) {
        if (e.argument() != "shading.headlight") throw;
        throw Error(e.category(), "--headlight", e.rule());
      }
    }
  }
}

/// --view, --azimuth/--elevation, --eye/--up and --distance replace the scene's camera
/// orientation (and distance) through the Camera calls scene files use.
template <class Args>
void apply_camera_flags(const Args& args, volren::Scene& scene) {
  const bool orientation =
      !args.view.empty() || args.azimuth || args.elevation || !args.eye.empty();
  const char* flag = !args.view.empty() ? "--view"
                     : args.azimuth     ? "--azimuth"
                     : args.elevation   ? "--elevation"
                                        : "--eye";
  if (scene.animation && orientation && !scene.animation->camera.rotation.empty()) {
    throw Error(ErrorCategory::invalid_argument, flag,
                "the scene's animation keys the camera's orientation "
                "(animation.camera_keyframes), which replaces it on every frame");
  }
  if (scene.animation && (args.distance || !args.eye.empty()) &&
      !scene.animation->camera.distance.empty()) {
    throw Error(ErrorCategory::invalid_argument, args.distance ? "--distance" : "--eye",
                "the scene's animation keys the camera's distance "
                "(animation.camera_keyframes), which replaces it on every frame");
  }
  volren::Camera& camera = scene.camera;
  if (args.distance) camera.distance = *args.distance;
  if (!args.view.empty()) camera.set_view(volren::parse_camera_view(args.view, "--view"));
  if (args.azimuth || args.elevation) {
    with_flag_names(
        [&] { camera.orbit(args.azimuth.value_or(0.0), args.elevation.value_or(0.0)); });
  }
  if (!args.eye.empty()) {
    const volren::Vec3 eye{args.eye.at(0), args.eye.at(1), args.eye.at(2)};
    const volren::Vec3 up = args.up.empty()
                                ? volren::Vec3{0.0f, -1.0f, 0.0f}
                                : volren::Vec3{args.up.at(0), args.up.at(1), args.up.at(2)};
    with_flag_names([&] { camera.look_at(eye, {0.0f, 0.0f, 0.0f}, up); });
  }
  with_flag_names([&] { camera.validate(); });
}

/// --clip-plane and --clip-box add clip objects to every pass, after the scene's own (so the
/// indices the scene's animation keys stay valid).
template <class Args>
void apply_clip_flags(const Args& args, volren::Scene& scene) {
  const volren::ClipUnits units = volren::parse_clip_units(args.clip_units, "--clip-units");
  volren::Clipping added;
  for (const std::array<float, 4>& v : args.clip_planes) {
    added.planes.push_back({{v[0], v[1], v[2]}, v[3], units});
  }
  for (const std::array<float, 6>& v : args.clip_boxes) {
    volren::ClipBox box;
    box.center = {v[0], v[1], v[2]};
    box.size = {v[3], v[4], v[5]};
    box.units = units;
    added.boxes.push_back(box);
  }
  // The library's rules, one flag occurrence at a time: "--clip-box: #2 size: each edge ...".
  const auto check = [](const volren::Clipping& one, const char* flag, std::size_t k) {
    try {
      volren::validate_clipping(one, "");
    } catch (const Error& e) {
      const std::string& at = e.argument();
      throw Error(
          e.category(), flag,
          "#" + std::to_string(k + 1) + " " + at.substr(at.rfind('.') + 1) + ": " + e.rule());
    }
  };
  for (std::size_t k = 0; k < added.planes.size(); ++k) {
    check({{added.planes[k]}, {}}, "--clip-plane", k);
  }
  for (std::size_t k = 0; k < added.boxes.size(); ++k) {
    check({{}, {added.boxes[k]}}, "--clip-box", k);
  }
  for (volren::Pass& pass : scene.passes) {
    pass.clipping.planes.insert(pass.clipping.planes.end(), added.planes.begin(),
                                added.planes.end());
    pass.clipping.boxes.insert(pass.clipping.boxes.end(), added.boxes.begin(), added.boxes.end());
  }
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
  command_->add_option(
      "-o,--output", a.output,
      "Output: .npy (float32 H x W x 4, RGBA, linear), .png (8-bit RGB after the "
      "scene's \"output\" options; normalized by default); for animated scenes "
      ".mp4 (H.264) or a PNG pattern such as frames_%04d.png. Default: the scene "
      "file's name in the current directory, as NAME.png, or for an animated scene "
      "NAME.mp4 (NAME_%04d.png in a build without MP4)");
  command_->add_option("--backend", a.backend, "auto | cpu | cuda; overrides the scene's backend")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  command_->add_option("--combine", a.combine,
                       "sum | composite: passes added, or composited in one march so that "
                       "they occlude each other (docs/combine.md); overrides the scene's");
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
  CLI::Option* view =
      command_
          ->add_option("--view", a.view,
                       "Camera orientation by name: front, back, left, right, top, bottom "
                       "(docs/conventions.md); replaces the scene's")
          ->check(CLI::IsMember({"front", "back", "left", "right", "top", "bottom"}));
  CLI::Option* azimuth = command_->add_option(
      "--azimuth", a.azimuth,
      "Camera azimuth in degrees about the vertical axis, from the front view (90 = right, "
      "-90 = left, 180 = back); replaces the scene's orientation");
  CLI::Option* elevation = command_->add_option(
      "--elevation", a.elevation,
      "Camera elevation in degrees, -90..90 (90 = top); with --azimuth (default 0)");
  CLI::Option* eye = command_
                         ->add_option("--eye", a.eye,
                                      "Camera eye X Y Z, looking at the box centre; sets the "
                                      "distance to |eye| and replaces the scene's orientation")
                         ->expected(3);
  CLI::Option* up =
      command_
          ->add_option("--up", a.up,
                       "With --eye: the world direction X Y Z shown upwards (default 0 -1 0)")
          ->expected(3);
  CLI::Option* distance = command_->add_option(
      "--distance", a.distance, "Camera distance from the box centre (overrides the scene)");
  view->excludes(azimuth)->excludes(elevation)->excludes(eye);
  eye->excludes(azimuth)->excludes(elevation)->excludes(distance);
  up->needs(eye);
  command_->add_option("--colormap", a.colormaps,
                       "NAME: every pass takes the built-in colormap NAME; I:NAME: pass I only "
                       "(repeatable; docs/transfer.md)");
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
  command_->add_option(
      "--clip-plane", a.clip_planes,
      "Clip plane NX NY NZ D added to every pass: keeps the side the normal points "
      "to, dot(normalize(N), x) >= D (docs/clipping.md); repeatable");
  command_->add_option(
      "--clip-box", a.clip_boxes,
      "Axis-aligned clip box CX CY CZ SX SY SZ (centre, edge lengths) added to every "
      "pass: keeps its inside; repeatable");
  command_
      ->add_option("--clip-units", a.clip_units,
                   "Units of --clip-plane and --clip-box: box (world, the box is [-b, b]; "
                   "default) or physical (element_size units from the box centre)")
      ->check(CLI::IsMember({"box", "physical"}));
  command_->add_option("--mode", a.mode,
                       "Rendering mode of every pass: composite | mip | minip | average | "
                       "attenuated_mip | isosurface (overrides the scene; docs/modes.md)");
  command_->add_option("--iso-level", a.iso_level,
                       "Isosurface level of every pass's value f_e * E (overrides the scene)");
  command_->add_option("--interpolation", a.interpolation,
                       "Interpolation of every pass: trilinear | cubic_bspline | catmull_rom "
                       "(overrides the scene; docs/interpolation.md)");
  command_->add_option("--shading", a.shading,
                       "Shading model of every pass: table | lambert | blinn_phong | none "
                       "(overrides the scene; docs/shading.md)");
  command_
      ->add_option("--headlight", a.headlight,
                   "Headlight colour R G B of every pass: a light at the eye, added to the "
                   "pass's lights (docs/shading.md)")
      ->expected(3);
  command_->add_flag("-v,--verbose", a.verbose,
                     "Print backend, device, image size and render time to stderr");
  command_->add_flag("-q,--quiet", a.quiet,
                     "No progress bar or notes (warnings and errors are still printed)");
}

RenderCommand::~RenderCommand() = default;

bool RenderCommand::selected() const { return command_->parsed(); }

int RenderCommand::run() const {
  const Args& args = *args_;
  // An output given is checked before the scene is loaded (which may read large volumes); the
  // default one depends on the scene.
  if (!args.output.empty()) {
    (void)with_flag_names([&] { return volren::output_kind(args.output); });
  }
  const auto note = [&](const std::string& text) {
    if (!args.quiet) std::cerr << "volren: note: " << text << "\n";
  };

  const bool tty = !args.quiet && ::isatty(STDERR_FILENO) == 1;
  ProgressBar bar(tty);
  bool still = false;  // known once the output is: a still's progress is its one render's
  const volren::SceneFile file = volren::SceneFile::load(args.scene);
  volren::RendererOptions options;
  options.backend =
      args.backend.empty() ? file.backend() : volren::parse_backend(args.backend, "--backend");
  options.threads = args.threads;
  options.device = args.device;
  if (tty) {
    options.progress = [&](const volren::RenderProgress& p) {
      if (still) bar.show_render(p);
    };
  }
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
  if (!args.combine.empty()) scene.combine = volren::parse_pass_combine(args.combine, "--combine");
  if (args.width) scene.width = *args.width;
  if (args.height) scene.height = *args.height;
  if (scene.width == 0 || scene.height == 0) {
    // A scene without "image" leaves the size to the command line.
    throw Error(ErrorCategory::invalid_argument, scene.width == 0 ? "--width" : "--height",
                "the scene has no \"image\" size; give --width and --height (or the scene's "
                "\"image\": {\"width\": W, \"height\": H})");
  }
  apply_camera_flags(args, scene);
  apply_clip_flags(args, scene);
  apply_mode_flags(args, scene);
  apply_interpolation_flag(args, scene);
  apply_shading_flags(args, scene);
  for (const std::string& c : args.colormaps) {
    volren::apply_colormap_choice(scene.passes, c, "--colormap");
  }

  const bool defaulted = args.output.empty();
  const fs::path out =
      defaulted ? volren::default_output_path(args.scene, scene) : fs::path(args.output);
  const volren::OutputKind kind = with_flag_names([&] { return volren::output_kind(out); });
  const bool movie = kind == volren::OutputKind::mp4 || kind == volren::OutputKind::png_sequence;
  still = !movie;
  if (!args.frames.empty() && !scene.animation) {
    throw Error(ErrorCategory::invalid_argument, "--frames",
                "the scene has no \"animation\" (docs/animation.md), so it has no frames to "
                "select; it renders one image (-o OUT.png or OUT.npy)");
  }
  if (!args.frames.empty() && !movie) {
    throw Error(ErrorCategory::invalid_argument, "--frames",
                "selects frames of a movie output (.mp4 or frames_%04d.png); for one frame of "
                "the animation as an image use --frame N");
  }

  volren::RenderFileOptions render;
  render.frame = args.frame.value_or(0);
  if (!args.frames.empty()) {
    std::tie(render.sequence.first, render.sequence.last) =
        frame_range(args.frames, scene.animation->frames);
  }
  render.sequence.note = note;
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
  if (args.verbose) {
    print_verbose(renderer, scene, report);
  } else if (defaulted && !args.quiet) {
    std::cerr << "volren: wrote " << out.string() << "\n";
  }
  return 0;
}

}  // namespace volren_cli
