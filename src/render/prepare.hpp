// Validation of public scene descriptions (SPEC §12) and their reduction to
// the plain parameters the integrator uses.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "render/backend.hpp"
#include "volren/camera.hpp"
#include "volren/image.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"

namespace volren::detail {

/// SPEC §4 default step for emission dims n.
float default_step(const Dims& n);

/// SPEC §2 half extents b of the box for emission dims n and spacing s.
Vec3 box_half_extent(const Dims& n, Vec3 spacing);

/// A pass's clip planes and boxes (validated) as world-coordinate slabs for emission dims n and
/// spacing s: one per plane, three per box (its axes in order).
std::vector<core::ClipSlab> clip_slabs(const Clipping& clipping, const Dims& n, Vec3 spacing);

core::CameraParams make_camera_params(const Camera& camera, int width, int height);

/// A pass's transfer functions as the integrator sees them (docs/transfer.md): t's window (E's
/// automatic window when E has none) and the table size. Throws Error naming `at`.opacity[k].value
/// when an opacity curve's value lies above 1.
core::TransferParams transfer_params(const Pass& pass, const std::string& at);

/// Validates everything and builds the PreparedScene. Throws Error naming the
/// argument (e.g. "passes[1].opacity_threshold"); calls `warn` for problems
/// that do not stop the render. Nothing is modified on failure. With PassCombine::composite the
/// passes also share one step and threshold (prepare_combined).
PreparedScene prepare_scene(std::span<const Pass> passes, const Camera& camera, int width,
                            int height, int max_image_dimension,
                            const std::function<void(Warning)>& warn,
                            PassCombine combine = PassCombine::sum);

/// The combined march's shared parameters (docs/combine.md): Delta = the smallest step of the
/// passes, written into every pass's params.step; tau = the largest threshold. This is the one
/// place that decides whether the passes can be composited together (at most
/// core::kMaxCombinedPasses passes; a step that would take more than core::kMaxSamplesPerRay
/// samples across the passes' boxes is an error naming that pass's step).
void prepare_combined(std::span<const Pass> passes, PreparedScene& scene);

/// Checks a rendered image, so no NaN or Inf leaves the renderer. Where a pass renders NaN/Inf
/// voxels it was allowed to (Pass::allow_nonfinite), the non-finite values become 0 and `warn`
/// says so (code "nonfinite_pixels"). Otherwise every input was finite and the light of some
/// rays overflowed float: Error(invalid_argument) naming the largest input (a light colour, a
/// factor, a colour or a volume) and the count.
void check_rendered_image(std::span<const Pass> passes, Image& image,
                          const std::function<void(Warning)>& warn);

}  // namespace volren::detail
