// The file-format subcommands of `volren`: `info FILE`, `lut OUT` and the HDF5 form of
// `phantom OUT.h5` (docs/formats.md).
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace volren_cli {

/// Adds `info` and `lut` to the application; after parsing, run() executes whichever was chosen.
class IoCommands {
 public:
  explicit IoCommands(CLI::App& app);
  ~IoCommands();
  IoCommands(const IoCommands&) = delete;
  IoCommands& operator=(const IoCommands&) = delete;

  /// True when the parsed command line chose one of these subcommands.
  bool selected() const;
  /// Runs the chosen subcommand; returns the exit code (errors are thrown as volren::Error).
  int run() const;

 private:
  struct Args;
  std::unique_ptr<Args> args_;
  CLI::App* info_ = nullptr;
  CLI::App* lut_ = nullptr;
};

/// True when `path` names an HDF5 file by its extension (.h5, .hdf5, .he5, .hdf).
bool is_hdf5_path(const std::string& path);

/// `volren phantom OUT.h5`: the SPEC §13 look-alike as one HDF5 file with the datasets
/// /anatomy/average_brain and /expression/3A10, each with the element_size_um attribute.
int run_phantom_hdf5(const std::string& path, const std::vector<std::size_t>& size,
                     std::uint32_t seed, bool verbose);

}  // namespace volren_cli
