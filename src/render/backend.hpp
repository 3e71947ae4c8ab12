// The boundary between the Renderer and its backends (CPU, CUDA).
//
// The Renderer validates the public description of a scene and reduces it to
// a PreparedScene; a backend only turns PreparedScenes into images. Backends
// never see invalid input and never throw for it; they throw volren::Error for
// their own failures (device memory, runtime errors).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/combine.hpp"
#include "core/kernel_params.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"

namespace volren::detail {

/// A volume's window as the samplers apply it (Volume::effective_window; off when it has none).
core::SampleWindow sample_window_of(const Volume& volume);

/// One validated pass. `params.lights` and `params.clips` are null here: each backend points
/// them at its own copies of `lights` and `clips`.
struct PreparedPass {
  const Pass* pass = nullptr;  ///< the caller's pass, alive for the duration of render()
  core::PassParams params{};
  std::vector<Light> lights;
  std::vector<core::ClipSlab> clips;  ///< Pass::clipping in world coordinates
};

struct PreparedScene {
  std::vector<PreparedPass> passes;
  core::CameraParams camera{};
  int width = 0;
  int height = 0;
  /// sum: a backend renders each pass on its own and adds the images. composite: one march
  /// over all passes (core::integrate_combined) with `combined`; every pass's params.step is
  /// then combined.step.
  PassCombine combine = PassCombine::sum;
  core::CombinedParams combined{};
  /// RendererOptions::progress, or null. The Renderer reports the start and the end of a call;
  /// a backend may report between them, on the calling thread, with done increasing.
  const std::function<void(const RenderProgress&)>* progress = nullptr;
};

class BackendImpl {
 public:
  virtual ~BackendImpl() = default;
  virtual Backend kind() const = 0;
  virtual std::string device_name() const = 0;
  virtual int max_image_dimension() const = 0;
  /// Render all passes into `out` (already sized width x height), combined as scene.combine says.
  virtual void render(const PreparedScene& scene, Image& out) = 0;
  virtual MemoryReport memory_report() const { return {}; }
  virtual void release() {}
};

std::unique_ptr<BackendImpl> make_cpu_backend(int threads);

#if defined(VOLREN_HAVE_CUDA)
/// Throws Error(unsupported) when `device` is not a usable CUDA device.
std::unique_ptr<BackendImpl> make_cuda_backend(int device);
/// Number of usable CUDA devices (0 when the driver or a device is missing).
int cuda_device_count() noexcept;
/// The name of CUDA device `device` (cudaGetDeviceProperties), "" when it cannot be read.
std::string cuda_device_name(int device);
#endif

}  // namespace volren::detail
