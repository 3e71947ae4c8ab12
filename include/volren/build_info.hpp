// What this build of volren can do: its version, backends (and the CUDA devices found), volume
// file formats and movie support, as `volren --version` prints them.
#pragma once

#include <string>
#include <vector>

namespace volren {

struct BuildInfo {
  std::string version;  ///< the project version, e.g. "0.1.0"
  /// Backends compiled in: "cpu", and "cuda" when built with -DVOLREN_CUDA=ON.
  std::vector<std::string> backends;
  /// The usable CUDA devices' names, by ordinal (cuda_device_names()); empty without any.
  std::vector<std::string> cuda_devices;
  /// Volume formats scene files can read: "raw" always, then "hdf5", "tiff", "nrrd", "nifti"
  /// where the build found their libraries (have_hdf5() and so on).
  std::vector<std::string> volume_formats;
  /// MovieWriter::mp4_supported(): .mp4 output (libav); PNG sequences are always written.
  bool mp4 = false;
};

/// Asks the CUDA runtime for its devices (when the CUDA backend is compiled in), nothing else.
BuildInfo build_info();

/// build_info() as the lines `volren --version` prints (no newline after the last):
///   volren 0.1.0
///   backends: cpu, cuda (device 0: NVIDIA ...)   or   backends: cpu (no CUDA backend in this
///   build) volume formats: raw, hdf5, tiff, nrrd, nifti movies: mp4, png sequences or   movies:
///   png sequences (no MP4: ...)
std::string to_string(const BuildInfo& info);

}  // namespace volren
