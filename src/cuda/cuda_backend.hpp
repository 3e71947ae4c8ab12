// Host-side view of the CUDA backend for benchmarks and diagnostics: the GPU
// time of the last frame's stages, measured with CUDA events on the backend's
// stream. Plain C++ (no CUDA headers), so g++-compiled programs can use it.
#pragma once

#include "render/backend.hpp"

namespace volren::detail {

struct CudaFrameTimings {
  float upload_ms = 0.0f;    ///< volume and light uploads
  float render_ms = 0.0f;    ///< the pass kernels
  float readback_ms = 0.0f;  ///< device -> host copy of the image
  float total_ms = 0.0f;     ///< first upload to end of readback
};

/// Timings of the last render(); throws Error(invalid_argument) when
/// `backend` is not the CUDA backend.
CudaFrameTimings cuda_frame_timings(const BackendImpl& backend);

/// Fault injection for tests: after `successes` more device or pinned-host
/// allocations succeed, the next one fails with cudaErrorMemoryAllocation as
/// if the card had run out (without calling the runtime). A negative value
/// disarms it (the default). Process-wide; not for use while rendering on
/// other threads.
void cuda_fail_allocation_after(int successes) noexcept;

}  // namespace volren::detail
