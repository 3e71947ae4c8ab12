// `volren`: the command-line front end -- a thin layer over the C++ API.
//
//   volren render SCENE.json -o OUT.npy|OUT.png [--backend ...] [--threads N] [--device N] ...
//   volren phantom OUTPREFIX [--size X Y Z] [--seed N]
//
// Exit codes: 0 success; 2 bad input (usage, invalid_argument, io); 1 anything else.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;
constexpr int kIntMax = std::numeric_limits<int>::max();

enum class OutputFormat { npy, png };

OutputFormat output_format(const fs::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".npy") return OutputFormat::npy;
  if (ext == ".png") return OutputFormat::png;
  throw volren::Error(volren::ErrorCategory::invalid_argument, "--output",
                      "unsupported extension \"" + out.extension().string() + "\" of " +
                          out.string() + "; expected .npy (float32 H x W x 4) or .png");
}

void print_warnings(volren::Renderer& renderer) {
  for (const volren::Warning& w : renderer.take_warnings()) {
    std::cerr << "volren: warning: " << w.message << "\n";
  }
}

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string backend;
  int threads = 0;
  int device = 0;
  std::optional<int> width;
  std::optional<int> height;
  bool verbose = false;
};

int run_render(const RenderArgs& args) {
  const fs::path out = args.output;
  // Checked before the (possibly long) render; the writer still reports anything else.
  const OutputFormat format = output_format(out);
  const fs::path out_dir = out.parent_path();
  std::error_code ec;
  if (!out_dir.empty() && !fs::is_directory(out_dir, ec)) {
    throw volren::Error(volren::ErrorCategory::io, out.string(),
                        "cannot write: directory " + out_dir.string() + " does not exist");
  }

  volren::Scene scene;
  try {
    scene = volren::load_scene(args.scene);
  } catch (const volren::Error& e) {
    // Name the file as well as the key path inside it (unless the file itself is the problem).
    if (e.argument() == args.scene) throw;
    throw volren::Error(e.category(), args.scene, e.what());
  }
  if (args.width) scene.width = *args.width;
  if (args.height) scene.height = *args.height;

  volren::RendererOptions options;
  options.backend =
      args.backend.empty() ? scene.backend : volren::parse_backend(args.backend, "--backend");
  options.threads = args.threads;
  options.device = args.device;
  volren::Renderer renderer(options);

  volren::Image image;
  const auto start = std::chrono::steady_clock::now();
  try {
    image = renderer.render(scene.passes, scene.camera, scene.width, scene.height);
  } catch (...) {
    print_warnings(renderer);
    throw;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_warnings(renderer);

  if (format == OutputFormat::npy) {
    volren::write_npy(out, image);
  } else {
    volren::write_png(out, image, 8);
  }

  if (args.verbose) {
    std::cerr << "volren: backend " << volren::to_string(renderer.backend()) << " on "
              << renderer.device_name() << "\n"
              << "volren: image " << scene.width << "x" << scene.height << ", "
              << scene.passes.size() << (scene.passes.size() == 1 ? " pass" : " passes") << "\n"
              << "volren: render time " << seconds << " s\n"
              << "volren: wrote " << out.string() << "\n";
  }
  return 0;
}

struct PhantomArgs {
  std::string prefix;
  std::vector<std::size_t> size{800, 500, 500};
  std::uint32_t seed = 1;
  bool verbose = false;
};

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

nlohmann::ordered_json vec_json(volren::Vec3 v) {
  return nlohmann::ordered_json::array({round3(v.x), round3(v.y), round3(v.z)});
}

// One line with ", " and ": " separators, as the examples in SPEC §14 are written.
std::string inline_json(const nlohmann::ordered_json& j) {
  if (j.is_primitive()) return j.dump();
  std::string out = j.is_object() ? "{" : "[";
  std::size_t i = 0;
  for (const auto& [key, value] : j.items()) {
    if (i++ > 0) out += ", ";
    if (j.is_object()) out += nlohmann::ordered_json(key).dump() + ": ";
    out += inline_json(value);
  }
  return out + (j.is_object() ? "}" : "]");
}

// Like dump(2), but anything that fits on one line (dims, colours, rotations) stays there.
// `column` is where the value starts on its line.
void write_json(const nlohmann::ordered_json& j, std::size_t indent, std::size_t column,
                std::string& out) {
  constexpr std::size_t kWidth = 100;
  const std::string flat = inline_json(j);
  if (j.is_primitive() || column + flat.size() <= kWidth) {
    out += flat;
    return;
  }
  const std::string pad(indent + 2, ' ');
  out += j.is_object() ? "{\n" : "[\n";
  std::size_t i = 0;
  for (const auto& [key, value] : j.items()) {
    const std::string lead =
        pad + (j.is_object() ? nlohmann::ordered_json(key).dump() + ": " : std::string());
    out += lead;
    write_json(value, indent + 2, lead.size(), out);
    out += ++i < j.size() ? ",\n" : "\n";
  }
  out += std::string(indent, ' ') + (j.is_object() ? "}" : "]");
}

// The SPEC §13 case-study settings applied to the generated volumes.
std::string phantom_scene_json(const volren::Phantom& phantom, const std::string& anatomy_file,
                               const std::string& expression_file) {
  using nlohmann::ordered_json;
  const volren::Dims d = phantom.anatomy.dims();
  // The paper renders its 800 x 500 x 500 volumes at 800 x 500 pixels: keep that ratio of
  // pixels to voxels along x.
  const double scale = static_cast<double>(d.x) / 800.0;
  const long width = std::max(1L, std::lround(800.0 * scale));
  const long height = std::max(1L, std::lround(500.0 * scale));

  // One white light above and to the left of the eye, so the side facing the camera is lit
  // and the gradients show as shading.
  volren::Camera camera;
  camera.rotate(90, 0, 0).rotate(-15, 15, 15);
  const volren::Vec3 up = -camera.rotation.column(1);  // image rows grow along +y^
  const volren::Vec3 left = -camera.rotation.column(0);
  const volren::Vec3 light = camera.eye() + 4.0f * up + 2.0f * left;

  const auto raw_entry = [&](const std::string& file) {
    return ordered_json{{"raw", file},
                        {"dims", {d.x, d.y, d.z}},
                        {"type", volren::to_string(phantom.anatomy.type())},
                        {"endian", "little"}};
  };
  ordered_json pass_common{{"reflection", "one"},
                           {"illumination", "hg"},
                           {"opacity_threshold", 0.95},
                           {"element_size", vec_json(phantom.element_size_um)},
                           {"gradient", "on_the_fly"}};
  ordered_json anatomy_pass{{"emission", "anatomy"}, {"absorption", "anatomy"}};
  anatomy_pass.update(pass_common);
  anatomy_pass["color"] = {1, 1, 1};
  ordered_json expression_pass{{"emission", "expression"}, {"absorption", "expression"}};
  expression_pass.update(pass_common);
  expression_pass["color"] = {0.2, 1.0, 0.3};  // the paper's structure channel is green

  ordered_json scene{
      {"image", {{"width", width}, {"height", height}}},
      {"backend", "auto"},
      {"camera",
       {{"focal_length", 3.0},
        {"distance", 6.0},
        {"x_offset", 0.0},
        {"rotate", {{90, 0, 0}, {-15, 15, 15}}}}},
      {"lights", {{{"position", vec_json(light)}, {"color", {1, 1, 1}}}}},
      {"volumes",
       {{"anatomy", raw_entry(anatomy_file)},
        {"expression", raw_entry(expression_file)},
        {"one", {{"constant", 1.0}}},
        {"hg", {{"henyey_greenstein", {{"size", 64}, {"g", 0.8}}}}}}},
      {"passes", {anatomy_pass, expression_pass}},
  };
  std::string text;
  write_json(scene, 0, 0, text);
  return text + "\n";
}

int run_phantom(const PhantomArgs& args) {
  if (args.prefix.empty()) {
    throw volren::Error(volren::ErrorCategory::invalid_argument, "OUTPREFIX", "is empty");
  }
  const fs::path prefix = args.prefix;
  const std::string stem = prefix.filename().string();
  if (stem.empty() || stem == "." || stem == "..") {
    throw volren::Error(volren::ErrorCategory::invalid_argument, "OUTPREFIX",
                        "must end in a file name prefix, got \"" + args.prefix + "\"");
  }
  const fs::path dir = prefix.parent_path();
  const std::string anatomy_file = stem + "_anatomy.raw";
  const std::string expression_file = stem + "_expression.raw";

  volren::PhantomOptions options;
  options.dims = {args.size.at(0), args.size.at(1), args.size.at(2)};
  options.seed = args.seed;
  const auto start = std::chrono::steady_clock::now();
  const volren::Phantom phantom = volren::make_phantom(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Volumes first: the scene file is only written once what it points at exists.
  volren::write_raw(dir / anatomy_file, phantom.anatomy);
  volren::write_raw(dir / expression_file, phantom.expression);
  const fs::path scene_path = dir / (stem + ".json");
  volren::write_text_file(scene_path, phantom_scene_json(phantom, anatomy_file, expression_file));
  if (args.verbose) {
    std::cerr << "volren: phantom " << options.dims.x << "x" << options.dims.y << "x"
              << options.dims.z << " (seed " << options.seed << ") generated in " << seconds
              << " s\n"
              << "volren: wrote " << (dir / anatomy_file).string() << ", "
              << (dir / expression_file).string() << ", " << scene_path.string() << "\n";
  }
  return 0;
}

int exit_code_for(volren::ErrorCategory category) {
  return category == volren::ErrorCategory::invalid_argument ||
                 category == volren::ErrorCategory::io
             ? kExitBadInput
             : kExitFailure;
}

int run(int argc, char** argv) {
  CLI::App app{"volren: GPU-accelerated direct volume renderer", "volren"};
  app.set_version_flag("--version", std::string("volren ") + VOLREN_VERSION);
  app.require_subcommand(1);

  RenderArgs render;
  CLI::App* render_cmd = app.add_subcommand("render", "Render a JSON scene file (SPEC §14)");
  render_cmd->add_option("scene", render.scene, "Scene file (JSON)")->required();
  render_cmd
      ->add_option("-o,--output", render.output,
                   "Output image: .npy (float32 H x W x 4, RGBA, linear) or .png (8-bit RGB, "
                   "normalized)")
      ->required();
  render_cmd
      ->add_option("--backend", render.backend, "auto | cpu | cuda; overrides the scene's backend")
      ->check(CLI::IsMember({"auto", "cpu", "cuda"}));
  render_cmd
      ->add_option("--threads", render.threads, "CPU worker threads (0 = all hardware threads)")
      ->check(CLI::Range(0, kIntMax));
  render_cmd->add_option("--device", render.device, "CUDA device ordinal")
      ->check(CLI::Range(0, kIntMax));
  render_cmd->add_option("--width", render.width, "Image width in pixels (overrides the scene)")
      ->check(CLI::Range(1, kIntMax));
  render_cmd->add_option("--height", render.height, "Image height in pixels (overrides the scene)")
      ->check(CLI::Range(1, kIntMax));
  render_cmd->add_flag("-v,--verbose", render.verbose,
                       "Print backend, device, image size and render time to stderr");

  PhantomArgs phantom;
  CLI::App* phantom_cmd =
      app.add_subcommand("phantom",
                         "Write the case-study phantom (SPEC §13): OUTPREFIX_anatomy.raw, "
                         "OUTPREFIX_expression.raw (float32, little endian) and OUTPREFIX.json");
  phantom_cmd->add_option("outprefix", phantom.prefix, "Output path prefix")->required();
  phantom_cmd->add_option("--size", phantom.size, "Volume dims X Y Z")
      ->expected(3)
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 31))
      ->capture_default_str();
  phantom_cmd->add_option("--seed", phantom.seed, "Layout seed")->capture_default_str();
  phantom_cmd->add_flag("-v,--verbose", phantom.verbose, "Print what was written to stderr");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::cerr << "volren: error: " << e.what() << "\n"
              << "Run 'volren --help' or 'volren <command> --help' for usage.\n";
    return kExitBadInput;
  }

  if (app.got_subcommand(render_cmd)) return run_render(render);
  return run_phantom(phantom);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const volren::Error& e) {
    std::cerr << "volren: error: " << e.what() << "\n";
    return exit_code_for(e.category());
  } catch (const std::bad_alloc&) {
    std::cerr << "volren: error: out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "volren: error: " << e.what() << "\n";
    return kExitFailure;
  } catch (...) {
    std::cerr << "volren: error: unknown failure\n";
    return kExitFailure;
  }
}
