// Shared by the libFuzzer targets: a per-process scratch directory for inputs that readers
// must see as files, and the resource settings every target runs under.
//
// Any exception other than volren::Error escaping a target is a bug (the library's only
// error type), so targets catch volren::Error alone and let libFuzzer report the rest.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "volren/formats.hpp"
#include "volren/limits.hpp"

namespace volren::fuzz {

/// Host-memory limit for fuzzing: a header claiming a large size must be rejected by the
/// library's limit check, not reach the allocator (libFuzzer's -malloc_limit_mb would then
/// report it as a crash) -- and small volumes keep executions fast.
inline constexpr std::size_t kMaxHostBytes = std::size_t{16} << 20;

/// A directory unique to this process, created on first use and removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    std::filesystem::path d = std::filesystem::path(tmp != nullptr && *tmp ? tmp : "/tmp") /
                              ("volren_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

/// Writes `size` bytes to `name` in the scratch directory (replacing it) and returns the path.
inline std::filesystem::path write_file(std::string_view name, const void* data,
                                        std::size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness itself failed: not a finding about volren
  return p;
}

/// Settings every target applies in LLVMFuzzerInitialize.
inline void initialize() {
  set_max_host_bytes(kMaxHostBytes);
  (void)scratch_dir();
}

/// Aborts with a message: an invariant that must hold for every input failed.
[[noreturn]] inline void invariant_failed(const char* what) {
  std::fprintf(stderr, "volren fuzz invariant failed: %s\n", what);
  std::abort();
}

/// The invariants of a volume a reader returned: dims >= 1 with voxel_count() and bytes()
/// agreeing with them, spacing finite and > 0, and every voxel readable (the sum over at()
/// touches all of them, so a reader that returned a short buffer shows up under
/// AddressSanitizer; stats() scans them once more the way prepare_scene does).
inline void check_loaded_volume(const LoadedVolume& loaded) {
  const Volume& v = loaded.volume;
  const Dims d = v.dims();
  if (d.x < 1 || d.y < 1 || d.z < 1 || v.voxel_count() != d.count() ||
      v.bytes() != d.count() * bytes_per_sample(v.type())) {
    invariant_failed("inconsistent dims or size");
  }
  const Vec3 s = loaded.spacing;
  if (!(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.z) && s.x > 0 && s.y > 0 &&
        s.z > 0)) {
    invariant_failed("spacing not finite and > 0");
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
}

}  // namespace volren::fuzz
