// What this build can do (see volren/build_info.hpp).
#include "volren/build_info.hpp"

#include <string>

#include "volren/formats.hpp"
#include "volren/movie.hpp"
#include "volren/renderer.hpp"

namespace volren {

namespace {

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

BuildInfo build_info() {
  BuildInfo info;
  info.version = VOLREN_VERSION;
  info.backends.push_back("cpu");
  if (cuda_compiled()) {
    info.backends.push_back("cuda");
    info.cuda_devices = cuda_device_names();
  }
  info.volume_formats.push_back("raw");
  if (have_hdf5()) info.volume_formats.push_back("hdf5");
  if (have_tiff()) info.volume_formats.push_back("tiff");
  if (have_nrrd()) info.volume_formats.push_back("nrrd");
  if (have_nifti()) info.volume_formats.push_back("nifti");
  info.mp4 = MovieWriter::mp4_supported();
  return info;
}

std::string to_string(const BuildInfo& info) {
  std::string out = "volren " + info.version + "\n";
  out += "backends: " + joined(info.backends);
  bool cuda = false;
  for (const std::string& b : info.backends) cuda = cuda || b == "cuda";
  if (!cuda) {
    out += " (no CUDA backend in this build)";
  } else if (info.cuda_devices.empty()) {
    out += " (no usable CUDA device found)";
  } else {
    std::string devices;
    for (std::size_t d = 0; d < info.cuda_devices.size(); ++d) {
      devices +=
          (d == 0 ? "" : "; ") + ("device " + std::to_string(d) + ": ") + info.cuda_devices[d];
    }
    out += " (" + devices + ")";
  }
  out += "\nvolume formats: " + joined(info.volume_formats) + "\n";
  out += info.mp4 ? "movies: mp4, png sequences"
                  : "movies: png sequences (no MP4: libav was not found when this build was "
                    "configured)";
  return out;
}

}  // namespace volren
