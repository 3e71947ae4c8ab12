// `volren info`, `volren lut` and `volren phantom OUT.h5`: thin layers over volren/formats.hpp.
#include "commands_io.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "volren/error.hpp"
#include "volren/formats.hpp"
#include "volren/illumination.hpp"
#include "volren/io.hpp"
#include "volren/phantom.hpp"

namespace volren_cli {

namespace fs = std::filesystem;

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

using Format = volren::VolumeFileFormat;

Format format_of(const std::string& path) { return volren::volume_file_format(path); }

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

int run_info(const std::string& file, const std::string& dataset, bool json) {
  if (format_of(file) == Format::raw) {
    throw volren::Error(volren::ErrorCategory::invalid_argument, file,
                        "raw files record no dims or type; nothing to report");
  }
  std::vector<std::string> warnings;
  const std::string report = volren::describe_volume_file(file, dataset, json, warnings);
  for (const std::string& w : warnings) std::cerr << "volren: warning: " << w << "\n";
  std::cout << report;
  return 0;
}

int run_lut(const std::string& out, int size, double g, const std::string& convention,
            bool verbose) {
  const Format format = format_of(out);
  if (format != Format::hdf5 && format != Format::nrrd && format != Format::raw) {
    throw volren::Error(volren::ErrorCategory::invalid_argument, out,
                        "unsupported extension; expected .h5 (dataset /henyey_greenstein), "
                        ".nrrd or .raw (float32, little endian)");
  }
  if (format == Format::nrrd && ends_with(lower(out), ".nhdr")) {
    throw volren::Error(volren::ErrorCategory::invalid_argument, out,
                        "write a .nrrd file (attached header), not .nhdr");
  }
  const float gf = static_cast<float>(g);
  const volren::Volume table = convention == "physical"
                                   ? volren::henyey_greenstein_physical(size, gf)
                                   : volren::henyey_greenstein(size, gf);
  if (format == Format::hdf5) {
    volren::write_hdf5(out, {volren::Hdf5Dataset{"/henyey_greenstein", table, std::nullopt}});
  } else if (format == Format::nrrd) {
    volren::write_nrrd(out, table);
  } else {
    volren::write_raw(out, table);
  }
  if (verbose) {
    std::cerr << "volren: wrote " << out << ": Henyey-Greenstein table " << size << "^3, g "
              << number(g) << ", " << convention << " convention\n";
  }
  return 0;
}

}  // namespace

struct IoCommands::Args {
  std::string info_file;
  std::string info_dataset;
  bool info_json = false;
  std::string lut_out;
  int lut_size = 64;
  double lut_g = 0.8;
  std::string lut_convention = "original";
  bool lut_verbose = false;
};

IoCommands::IoCommands(CLI::App& app) : args_(std::make_unique<Args>()) {
  info_ = app.add_subcommand("info",
                             "Describe a volume file: what it holds (channels, time points, "
                             "datasets), how to pick each, dims, type, spacing, value range");
  info_
      ->add_option("file", args_->info_file,
                   "HDF5, TIFF (or a folder or pattern of TIFF slices), NRRD or NIfTI file")
      ->required();
  info_->add_option("--dataset", args_->info_dataset, "Only this HDF5 dataset");
  info_->add_flag("--json", args_->info_json,
                  "Print the report as one JSON object (docs/formats.md)");

  lut_ = app.add_subcommand("lut", "Write a Henyey-Greenstein illumination table (SPEC §7)");
  lut_->add_option("out", args_->lut_out,
                   "Output: .h5 (dataset /henyey_greenstein), .nrrd, or .raw (float32 LE)")
      ->required();
  lut_->add_option("--size", args_->lut_size, "Table size n (n x n x n)")
      ->check(CLI::Range(2, 1024))
      ->capture_default_str();
  lut_->add_option("--g", args_->lut_g, "Anisotropy g")
      ->check(CLI::Range(-1.0, 1.0))
      ->capture_default_str();
  lut_->add_option("--convention", args_->lut_convention,
                   "original (the paper's angles) or physical (angles at texel centres)")
      ->check(CLI::IsMember({"original", "physical"}))
      ->capture_default_str();
  lut_->add_flag("-v,--verbose", args_->lut_verbose, "Print what was written to stderr");
}

IoCommands::~IoCommands() = default;

bool IoCommands::selected() const { return info_->parsed() || lut_->parsed(); }

int IoCommands::run() const {
  if (info_->parsed()) {
    return run_info(args_->info_file, args_->info_dataset, args_->info_json);
  }
  return run_lut(args_->lut_out, args_->lut_size, args_->lut_g, args_->lut_convention,
                 args_->lut_verbose);
}

bool is_hdf5_path(const std::string& path) { return format_of(path) == Format::hdf5; }

int run_phantom_hdf5(const std::string& path, const std::vector<std::size_t>& size,
                     std::uint32_t seed, bool verbose) {
  volren::PhantomOptions options;
  options.dims = {size.at(0), size.at(1), size.at(2)};
  options.seed = seed;
  const auto start = std::chrono::steady_clock::now();
  const volren::Phantom phantom = volren::make_phantom(options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  volren::write_hdf5(path, {{"/anatomy/average_brain", phantom.anatomy, phantom.element_size_um},
                            {"/expression/3A10", phantom.expression, phantom.element_size_um}});
  if (verbose) {
    std::cerr << "volren: phantom " << options.dims.x << "x" << options.dims.y << "x"
              << options.dims.z << " (seed " << seed << ") generated in " << seconds << " s\n"
              << "volren: wrote " << path
              << " (/anatomy/average_brain, /expression/3A10, element_size_um z, y, x)\n";
  }
  return 0;
}

}  // namespace volren_cli
