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

enum class Format { hdf5, tiff, nrrd, nifti, raw, unknown };

Format format_of(const std::string& path) {
  const std::string p = lower(path);
  if (is_hdf5_path(path)) return Format::hdf5;
  for (const char* e : {".tif", ".tiff"}) {
    if (ends_with(p, e)) return Format::tiff;
  }
  for (const char* e : {".nrrd", ".nhdr"}) {
    if (ends_with(p, e)) return Format::nrrd;
  }
  for (const char* e : {".nii", ".nii.gz", ".hdr"}) {
    if (ends_with(p, e)) return Format::nifti;
  }
  if (ends_with(p, ".raw")) return Format::raw;
  return Format::unknown;
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// Value range of the samples as stored (integers for uint8/uint16, not normalized), NaN and
// Inf left out and counted.
std::string range_text(const volren::Volume& v) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  std::size_t nonfinite = 0;
  const auto scan = [&](auto span) {
    for (auto x : span) {
      const double d = static_cast<double>(x);
      if (!std::isfinite(d)) {
        ++nonfinite;
        continue;
      }
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  };
  switch (v.type()) {
    case volren::SampleType::float32:
      scan(v.view<float>());
      break;
    case volren::SampleType::uint16:
      scan(v.view<std::uint16_t>());
      break;
    case volren::SampleType::uint8:
      scan(v.view<std::uint8_t>());
      break;
  }
  std::string out = lo <= hi ? "range [" + number(lo) + ", " + number(hi) + "]" : "range none";
  if (nonfinite > 0) out += ", " + std::to_string(nonfinite) + " NaN/Inf samples";
  return out;
}

std::string describe(const volren::LoadedVolume& loaded, const char* spacing_source) {
  const volren::Dims d = loaded.volume.dims();
  std::string type = loaded.stored_type;
  if (type != volren::to_string(loaded.volume.type())) {
    type += " (read as " + std::string(volren::to_string(loaded.volume.type())) + ")";
  }
  const volren::Vec3 s = loaded.spacing;
  return "dims " + std::to_string(d.x) + " x " + std::to_string(d.y) + " x " + std::to_string(d.z) +
         " (x, y, z), " + type + ", spacing " + number(s.x) + " " + number(s.y) + " " +
         number(s.z) + " (x, y, z; " +
         (loaded.spacing_from_file ? spacing_source : "not in the file") + "), " +
         range_text(loaded.volume) + ", auto window [" + number(loaded.volume.auto_window().lo) +
         ", " + number(loaded.volume.auto_window().hi) + "]";
}

void print_warnings(const volren::LoadedVolume& loaded) {
  for (const std::string& w : loaded.warnings) std::cerr << "volren: warning: " << w << "\n";
}

int run_info(const std::string& file, const std::string& dataset) {
  const Format format = format_of(file);
  if (format != Format::hdf5 && !dataset.empty()) {
    throw volren::Error(volren::ErrorCategory::invalid_argument, "--dataset",
                        "only HDF5 files have datasets; " + file + " is not one");
  }
  switch (format) {
    case Format::hdf5: {
      std::vector<std::string> names =
          dataset.empty() ? volren::list_hdf5_datasets(file) : std::vector<std::string>{dataset};
      std::cout << file << ": HDF5, " << names.size()
                << (names.size() == 1 ? " dataset" : " datasets") << "\n";
      for (const std::string& name : names) {
        try {
          const volren::LoadedVolume loaded = volren::read_hdf5(file, name);
          print_warnings(loaded);
          std::cout << "  " << name << ": " << describe(loaded, "element_size_um") << "\n";
        } catch (const volren::Error& e) {
          // A file may hold tables, strings or 4-D data next to its volumes: list them too.
          if (!dataset.empty() || e.category() != volren::ErrorCategory::unsupported) throw;
          std::cout << "  " << name << ": not a volume (" << e.what() << ")\n";
        }
      }
      return 0;
    }
    case Format::tiff:
    case Format::nrrd:
    case Format::nifti: {
      const char* name = format == Format::tiff   ? "TIFF stack"
                         : format == Format::nrrd ? "NRRD"
                                                  : "NIfTI";
      const char* source = format == Format::tiff   ? "resolution tags / ImageJ"
                           : format == Format::nrrd ? "axis spacings"
                                                    : "pixdim";
      const volren::LoadedVolume loaded = format == Format::tiff   ? volren::read_tiff_stack(file)
                                          : format == Format::nrrd ? volren::read_nrrd(file)
                                                                   : volren::read_nifti(file);
      print_warnings(loaded);
      std::cout << file << ": " << name << "\n  " << describe(loaded, source) << "\n";
      return 0;
    }
    case Format::raw:
      throw volren::Error(volren::ErrorCategory::invalid_argument, file,
                          "raw files record no dims or type; nothing to report");
    case Format::unknown:
      break;
  }
  throw volren::Error(volren::ErrorCategory::invalid_argument, file,
                      "unknown file type; expected .h5/.hdf5, .tif/.tiff, .nrrd/.nhdr or "
                      ".nii/.nii.gz/.hdr");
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
  std::string lut_out;
  int lut_size = 64;
  double lut_g = 0.8;
  std::string lut_convention = "original";
  bool lut_verbose = false;
};

IoCommands::IoCommands(CLI::App& app) : args_(std::make_unique<Args>()) {
  info_ = app.add_subcommand(
      "info", "Describe a volume file: dims, type, spacing, value range (every dataset of HDF5)");
  info_->add_option("file", args_->info_file, "HDF5, TIFF, NRRD or NIfTI file")->required();
  info_->add_option("--dataset", args_->info_dataset, "Only this HDF5 dataset");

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
  if (info_->parsed()) return run_info(args_->info_file, args_->info_dataset);
  return run_lut(args_->lut_out, args_->lut_size, args_->lut_g, args_->lut_convention,
                 args_->lut_verbose);
}

bool is_hdf5_path(const std::string& path) {
  const std::string p = lower(path);
  for (const char* e : {".h5", ".hdf5", ".he5", ".hdf"}) {
    if (ends_with(p, e)) return true;
  }
  return false;
}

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
