// libFuzzer target for one volume file reader of include/volren/formats.hpp, chosen at
// compile time: VOLREN_FUZZ_READER is a function LoadedVolume(const std::filesystem::path&)
// and VOLREN_FUZZ_EXTENSION the file name extension it expects (fuzz/CMakeLists.txt makes
// one target per reader with volren_fuzz_reader()).
//
// Invariants on success: dims >= 1 with bytes() = voxel count * sample size, spacing finite
// and > 0, and every voxel readable (the sum over at() touches all of them, so a reader that
// returned a short buffer shows up under AddressSanitizer).
#include <cmath>
#include <cstdint>
#include <optional>

#include "fuzz_support.hpp"
#include "volren/error.hpp"
#include "volren/formats.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  volren::fuzz::initialize();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = volren::fuzz::write_file("input" VOLREN_FUZZ_EXTENSION, data, size);
  std::optional<volren::LoadedVolume> loaded;
  try {
    loaded = volren::VOLREN_FUZZ_READER(path);
  } catch (const volren::Error&) {
    return 0;
  }
  const volren::Volume& v = loaded->volume;
  const volren::Dims d = v.dims();
  if (d.x < 1 || d.y < 1 || d.z < 1 || v.voxel_count() != d.count() ||
      v.bytes() != d.count() * volren::bytes_per_sample(v.type())) {
    volren::fuzz::invariant_failed("inconsistent dims or size");
  }
  const volren::Vec3 s = loaded->spacing;
  if (!(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) && s.x > 0 && s.y > 0 &&
        s.z > 0)) {
    volren::fuzz::invariant_failed("spacing not finite and > 0");
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < d.z; ++k) {
    for (std::size_t j = 0; j < d.y; ++j) {
      for (std::size_t i = 0; i < d.x; ++i) sum += v.at(i, j, k);
    }
  }
  (void)v.stats();
  volatile double sink = sum;  // keep the reads
  (void)sink;
  return 0;
}
