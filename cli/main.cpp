// `volren`: the command-line front end -- a thin layer over the C++ API.
//
//   volren render SCENE.json -o OUT.npy|.png|.mp4|frames_%04d.png [--frames A:B] [--quiet] ...
//                                              (cli/render_command.cpp)
//   volren phantom OUTPREFIX|OUT.h5 [--size X Y Z] [--seed N]
//   volren info FILE [--dataset NAME]          (cli/commands_io.cpp)
//   volren lut OUT.h5|OUT.nrrd|OUT.raw [--size N] [--g G] [--convention original|physical]
//
// Exit codes: 0 success; 2 bad input (usage, invalid_argument, io); 1 anything else.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands_io.hpp"
#include "render_command.hpp"
#include "volren/error.hpp"
#include "volren/io.hpp"
#include "volren/limits.hpp"
#include "volren/phantom.hpp"
#include "volren/renderer.hpp"
#include "volren/scene.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitFailure = 1;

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

  const volren_cli::RenderCommand render_command(app);  // cli/render_command.cpp

  PhantomArgs phantom;
  CLI::App* phantom_cmd =
      app.add_subcommand("phantom",
                         "Write the case-study phantom (SPEC §13): OUTPREFIX_anatomy.raw, "
                         "OUTPREFIX_expression.raw (float32, little endian) and OUTPREFIX.json; "
                         "or, when OUTPREFIX ends in .h5, one HDF5 file with the datasets "
                         "/anatomy/average_brain and /expression/3A10");
  phantom_cmd->add_option("outprefix", phantom.prefix, "Output path prefix")->required();
  phantom_cmd->add_option("--size", phantom.size, "Volume dims X Y Z")
      ->expected(3)
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 31))
      ->capture_default_str();
  phantom_cmd->add_option("--seed", phantom.seed, "Layout seed")->capture_default_str();
  phantom_cmd->add_flag("-v,--verbose", phantom.verbose, "Print what was written to stderr");

  const volren_cli::IoCommands io_commands(app);  // info, lut

  // Every subcommand allocates volumes or images: all take the host-memory limit.
  std::string max_memory;
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    sub->add_option("--max-memory", max_memory,
                    "Host memory volren may use for volumes and images, e.g. 8G or 512M "
                    "(default: VOLREN_MAX_MEMORY, else the physical memory)");
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::cerr << "volren: error: " << e.what() << "\n"
              << "Run 'volren --help' or 'volren <command> --help' for usage.\n";
    return kExitBadInput;
  }

  if (!max_memory.empty()) {
    volren::set_max_host_bytes(volren::parse_byte_size(max_memory, "--max-memory"));
  }
  if (render_command.selected()) return render_command.run();
  if (io_commands.selected()) return io_commands.run();
  if (volren_cli::is_hdf5_path(phantom.prefix)) {
    return volren_cli::run_phantom_hdf5(phantom.prefix, phantom.size, phantom.seed,
                                        phantom.verbose);
  }
  return run_phantom(phantom);
}

}  // namespace

int main(int argc, char** argv) {
#if defined(SIGXFSZ)
  // Past a file size limit (ulimit -f) a write then fails with EFBIG and the writer reports it
  // naming the file, instead of the signal killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
#endif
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
