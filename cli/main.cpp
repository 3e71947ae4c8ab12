// `volren`: the command-line front end -- a thin layer over the C++ API.
//
//   volren render SCENE.json [-o OUT.npy|.png|.mp4|frames_%04d.png] [--frames A:B] [--view V]
//                [--azimuth A --elevation E] [--eye X Y Z [--up X Y Z]] [--quiet] ...
//                                              (cli/render_command.cpp)
//   volren phantom OUTPREFIX|OUT.h5 [--size X Y Z] [--seed N]
//   volren info FILE [--dataset NAME]          (cli/commands_io.cpp)
//   volren lut OUT.h5|OUT.nrrd|OUT.raw [--size N] [--g G] [--convention original|physical]
//
//   volren --version                           (backends, CUDA devices, formats, movies)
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
#include <optional>
#include <string>
#include <vector>

#include "commands_io.hpp"
#include "render_command.hpp"
#include "volren/build_info.hpp"
#include "volren/error.hpp"
#include "volren/illumination.hpp"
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

// The SPEC §13 case-study settings applied to the generated volumes, which the scene names by
// the raw files they are written to.
volren::Scene phantom_scene(const volren::Phantom& phantom, const std::string& anatomy_file,
                            const std::string& expression_file) {
  const volren::Dims d = phantom.anatomy.dims();
  volren::Scene scene;
  // The paper renders its 800 x 500 x 500 volumes at 800 x 500 pixels: keep that ratio of
  // pixels to voxels along x.
  const double scale = static_cast<double>(d.x) / 800.0;
  scene.width = static_cast<int>(std::max(1L, std::lround(800.0 * scale)));
  scene.height = static_cast<int>(std::max(1L, std::lround(500.0 * scale)));
  scene.camera.rotate(90, 0, 0).rotate(-15, 15, 15);

  // One white light above and to the left of the eye, so the side facing the camera is lit
  // and the gradients show as shading. Three decimals keep the file readable.
  const volren::Vec3 up = -scene.camera.rotation.column(1);  // image rows grow along +y^
  const volren::Vec3 left = -scene.camera.rotation.column(0);
  const volren::Vec3 p = scene.camera.eye() + 4.0f * up + 2.0f * left;
  const auto mm = [](float v) { return static_cast<float>(std::round(v * 1000.0) / 1000.0); };
  const volren::Light light{{mm(p.x), mm(p.y), mm(p.z)}, {1.0f, 1.0f, 1.0f}};

  const volren::Volume one = volren::Volume::constant(1.0f);
  const volren::Volume hg = volren::henyey_greenstein(64, 0.8f);
  scene.volumes = {
      {"anatomy", phantom.anatomy}, {"expression", phantom.expression}, {"one", one}, {"hg", hg}};
  const volren::SampleType type = phantom.anatomy.type();
  scene.sources = {
      {"anatomy", volren::RawSource{anatomy_file, d, type, volren::Endian::little}},
      {"expression", volren::RawSource{expression_file, d, type, volren::Endian::little}},
      {"one", volren::ConstantSource{1.0f}},
      {"hg", volren::HenyeyGreensteinSource{64, 0.8f, volren::HgConvention::original}}};

  volren::Pass common;
  common.reflection = one;
  common.illumination = hg;
  common.opacity_threshold = 0.95f;
  common.element_size = phantom.element_size_um;
  common.lights = {light};
  volren::Pass anatomy = common;
  anatomy.emission = anatomy.absorption = phantom.anatomy;
  volren::Pass expression = common;
  expression.emission = expression.absorption = phantom.expression;
  expression.color = {0.2f, 1.0f, 0.3f};  // the paper's structure channel is green
  scene.passes = {anatomy, expression};
  return scene;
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
  volren::save_scene(scene_path, phantom_scene(phantom, anatomy_file, expression_file));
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
  // The backends (with the CUDA devices), formats and movie support of this build, through the
  // library; asked only when the flag is given.
  app.set_version_flag(
      "--version", [] { return volren::to_string(volren::build_info()); },
      "Print the version, backends, CUDA devices, formats and movie support");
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

  // CLI11 reads a word that names no subcommand as a stray argument and reports that a
  // subcommand is required; say which word it was instead. Options before the subcommand are
  // only --help and --version, which take no value, so the first other word is the subcommand.
  std::string names;
  std::vector<std::string> known;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known.push_back(sub->get_name());
  }
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    if (std::find(known.begin(), known.end(), word) == known.end()) {
      std::cerr << "volren: error: unknown subcommand '" << word << "' (expected one of: " << names
                << ")\n"
                << "Run 'volren --help' for usage.\n";
      return kExitBadInput;
    }
    break;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    std::string what = e.what();
    if (what == "A subcommand is required") {
      what = "a subcommand is required (one of: " + names + ")";
    }
    std::cerr << "volren: error: " << what << "\n"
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
