// Shared by the libFuzzer targets: a per-process scratch directory for inputs that readers
// must see as files, the resource settings every target runs under, and the watch on a reader
// call (ReadWatch: its peak heap bounded by its input and result, nothing printed).
//
// Any exception other than volren::Error escaping a target is a bug (the library's only
// error type), so targets catch volren::Error alone and let libFuzzer report the rest.
#pragma once

#include <sanitizer/allocator_interface.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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
inline std::filesystem::path write_file(std::string_view name, const void* data, std::size_t size) {
  const std::filesystem::path p = scratch_dir() / name;
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) std::abort();  // the harness itself failed: not a finding about volren
  return p;
}

// The heap while a ReadWatch is active: bytes allocated minus bytes freed since it started
// (frees of older blocks count too, so this can go below zero), and the highest it reached.
namespace heap {
inline std::atomic<bool> watching{false};
inline std::atomic<long long> live{0};
inline std::atomic<long long> peak{0};

inline void on_malloc(const volatile void*, std::size_t size) {
  if (!watching.load(std::memory_order_relaxed)) return;
  const long long now = live.fetch_add(static_cast<long long>(size)) + static_cast<long long>(size);
  long long high = peak.load();
  while (now > high && !peak.compare_exchange_weak(high, now)) {
  }
}
inline void on_free(const volatile void* p) {
  if (!watching.load(std::memory_order_relaxed) || p == nullptr) return;
  live.fetch_sub(static_cast<long long>(__sanitizer_get_allocated_size(p)));
}
}  // namespace heap

/// Settings every target applies in LLVMFuzzerInitialize.
inline void initialize() {
  set_max_host_bytes(kMaxHostBytes);
  (void)scratch_dir();
  __sanitizer_install_malloc_and_free_hooks(heap::on_malloc, heap::on_free);
}

/// Aborts with a message: an invariant that must hold for every input failed.
[[noreturn]] inline void invariant_failed(const char* what) {
  std::fprintf(stderr, "volren fuzz invariant failed: %s\n", what);
  std::abort();
}

/// Heap a reader call may use beyond what its input and result account for: the libraries'
/// own line buffers, directories and caches.
inline constexpr std::size_t kLibraryHeap = std::size_t{4} << 20;
/// What a header may claim per byte of input without being checked by decompressing: deflate's
/// bound (io_detail::kMaxDeflateRatio), times 5 for the library's copy plus a float32 volume of
/// 1-byte samples.
inline constexpr std::size_t kHeapPerInputByte = 1100 * 5;

/// Watches one reader call on an input of `input_bytes`: the heap it uses and what it prints.
/// finish() checks the invariants of the reliability rules (docs/reliability.md):
///  - nothing was printed to stderr (the libraries' printing goes through the C stream
///    `stderr`, which is swapped for a memory stream meanwhile; libFuzzer and the sanitizers
///    write to their own descriptors and are unaffected);
///  - the peak heap stayed within kLibraryHeap (`library_heap`) plus, when the call failed,
///    kHeapPerInputByte per input byte (a header claiming more than its data must fail before
///    anything is allocated for the claim), or, when it succeeded, four times the volume (its
///    own bytes and the library's copy before conversion, up to float64).
/// The host-memory limit stays kMaxHostBytes, far above that for small inputs: a reader that
/// checked a claim only against the host limit lets its library allocate it, and is caught.
class ReadWatch {
 public:
  explicit ReadWatch(std::size_t input_bytes, std::size_t library_heap = kLibraryHeap)
      : input_bytes_(input_bytes), library_heap_(library_heap) {
    std::fflush(stderr);
    saved_ = stderr;
    captured_ = open_memstream(&text_, &length_);
    if (captured_ == nullptr) std::abort();  // the harness failed, not volren
    stderr = captured_;
    heap::live = 0;
    heap::peak = 0;
    heap::watching = true;
  }
  ~ReadWatch() {
    if (captured_ != nullptr) stop();
    std::free(text_);
  }
  ReadWatch(const ReadWatch&) = delete;
  ReadWatch& operator=(const ReadWatch&) = delete;

  /// Ends the watch after the call failed (`loaded` null) or returned `loaded`.
  void finish(const LoadedVolume* loaded) {
    stop();
    if (length_ > 0) {
      std::fprintf(stderr, "volren fuzz: a library printed:\n%.*s\n", static_cast<int>(length_),
                   text_);
      invariant_failed("a library printed to stderr");
    }
    const long long peak = heap::peak.load();
    const double input = static_cast<double>(input_bytes_);
    const double bound = static_cast<double>(library_heap_) +
                         (loaded == nullptr ? static_cast<double>(kHeapPerInputByte) * input
                                            : 4.0 * static_cast<double>(loaded->volume.bytes()));
    if (static_cast<double>(peak) > bound) {
      std::fprintf(stderr,
                   "volren fuzz: peak heap %lld bytes for %zu input bytes (%s, bound %.0f)\n", peak,
                   input_bytes_, loaded == nullptr ? "failed" : "read", bound);
      invariant_failed("a reader used more heap than its input and result allow");
    }
  }

 private:
  void stop() {
    heap::watching = false;
    std::fflush(captured_);
    stderr = saved_;
    std::fclose(captured_);
    captured_ = nullptr;
  }

  std::size_t input_bytes_;
  std::size_t library_heap_;
  std::FILE* saved_ = nullptr;
  std::FILE* captured_ = nullptr;
  char* text_ = nullptr;
  std::size_t length_ = 0;
};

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
