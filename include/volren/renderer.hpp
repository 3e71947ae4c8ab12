// The renderer: validates a scene, picks a backend and renders images.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volren/camera.hpp"
#include "volren/combine.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/volume.hpp"

namespace volren {

enum class Backend { automatic, cpu, cuda };

const char* to_string(Backend backend) noexcept;
/// Parses "auto" | "cpu" | "cuda"; throws Error naming `argument`.
Backend parse_backend(std::string_view name, const std::string& argument = "backend");
/// True when this build has the CUDA backend and a usable device exists.
bool cuda_available();
/// True when this build has the CUDA backend (whether or not a device exists).
bool cuda_compiled() noexcept;
/// The names of the usable CUDA devices, by ordinal; empty without the CUDA backend, a driver
/// or a device.
std::vector<std::string> cuda_device_names();

/// The most CPU threads a renderer (or a sequence's finishing) may ask for: 4 x the hardware
/// threads, at least 64 and at most 1024. More threads than that only add memory and
/// scheduling; tens of thousands cannot be created at all.
int max_cpu_threads() noexcept;

/// How far one render call is: `done` of `total` pixels, counted once per pass (total =
/// width x height x passes), or once in all for PassCombine::composite (total = width x height).
struct RenderProgress {
  std::int64_t done = 0;
  std::int64_t total = 0;
};

struct RendererOptions {
  /// automatic: CUDA when a usable device exists, else CPU. The environment
  /// variable VOLREN_BACKEND (auto|cpu|cuda), when set, replaces `automatic`.
  Backend backend = Backend::automatic;
  /// CPU worker threads, in [0, max_cpu_threads()]; 0 = all hardware threads.
  int threads = 0;
  int device = 0;  ///< CUDA device ordinal
  /// Called during every render call, on the thread that called it: once with done = 0 before
  /// the backend starts, then (CPU backend) as tiles of 16 x 16 pixels finish, at most once per
  /// tile, and once with done = total when the image is complete. The CUDA backend reports the
  /// start and the end only. `done` never decreases within a call. It must not throw.
  std::function<void(const RenderProgress&)> progress{};
};

/// A problem that does not stop the render (negative absorption, NaN voxels
/// when allowed, no lights). `code` is a stable identifier such as
/// "negative_absorption"; front ends map it to their own warning form.
struct Warning {
  std::string code;
  std::string message;
};

/// What a backend holds in device memory (SPEC §10). The CPU backend keeps
/// nothing resident and reports empty lists.
struct ResidentVolume {
  std::uint64_t id = 0;
  std::uint64_t version = 0;
  Dims dims;
  SampleType type = SampleType::float32;
  std::size_t bytes = 0;
  std::vector<std::string> roles;  ///< e.g. {"emission", "absorption"}
};

struct MemoryReport {
  std::vector<ResidentVolume> volumes;
  std::size_t resident_bytes = 0;  ///< volumes plus buffers
  std::size_t buffer_bytes = 0;    ///< output, light and staging buffers
  std::uint64_t upload_count = 0;  ///< uploads since the renderer was created
  std::uint64_t upload_bytes = 0;
  std::size_t device_free_bytes = 0;
  std::size_t device_total_bytes = 0;

  // Transfer tables on the device (docs/transfer.md): one per distinct map, cached by content;
  // their bytes are part of buffer_bytes.
  std::size_t transfer_table_count = 0;
  std::size_t transfer_table_bytes = 0;
  std::uint64_t transfer_table_uploads = 0;  ///< since the renderer was created

  // Cubic B-spline coefficient volumes (docs/interpolation.md): one per volume a
  // Interpolation::cubic_bspline pass samples, in host memory on every backend (where they count
  // against the host-memory limit); the CUDA backend also holds them as textures, listed in
  // `volumes` with the role "bspline_coefficients".
  std::size_t bspline_coefficient_count = 0;
  std::size_t bspline_coefficient_bytes = 0;  ///< host bytes
};

namespace detail {
class BackendImpl;
}

class Renderer {
 public:
  explicit Renderer(RendererOptions options = {});
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Render one pass, or several passes combined as `combine` says: rendered separately and
  /// summed (PassCombine::sum), or composited together in one march (PassCombine::composite,
  /// docs/combine.md; at most 16 passes).
  Image render(const Pass& pass, const Camera& camera, int width, int height);
  Image render(std::span<const Pass> passes, const Camera& camera, int width, int height,
               PassCombine combine = PassCombine::sum);
  /// As render(), reusing `out`'s storage when its size matches.
  void render_into(std::span<const Pass> passes, const Camera& camera, int width, int height,
                   Image& out, PassCombine combine = PassCombine::sum);

  Backend backend() const;
  /// "CPU (N threads)" or the CUDA device's name.
  std::string device_name() const;
  /// Largest width and height this backend accepts.
  int max_image_dimension() const;

  MemoryReport memory_report() const;
  /// Free everything the backend holds (device volumes, buffers). The renderer stays usable.
  void release();

  /// Receives warnings; by default they are collected and returned by take_warnings().
  void set_warning_handler(std::function<void(const Warning&)> handler);
  std::vector<Warning> take_warnings();

 private:
  void warn(Warning w);
  std::unique_ptr<detail::BackendImpl> impl_;
  std::function<void(const RenderProgress&)> progress_;
  std::function<void(const Warning&)> warning_handler_;
  std::vector<Warning> pending_warnings_;
  std::set<std::string> reported_;  ///< warnings already reported (each once per renderer)
};

}  // namespace volren
