// Validation of public scene descriptions (SPEC §12) and their reduction to
// the plain parameters the integrator uses.
#pragma once

#include <functional>
#include <span>
#include <string>

#include "render/backend.hpp"
#include "volren/camera.hpp"
#include "volren/pass.hpp"
#include "volren/renderer.hpp"

namespace volren::detail {

/// SPEC §4 default step for emission dims n.
float default_step(const Dims& n);

/// SPEC §2 half extents b of the box for emission dims n and spacing s.
Vec3 box_half_extent(const Dims& n, Vec3 spacing);

core::CameraParams make_camera_params(const Camera& camera, int width, int height);

/// Validates everything and builds the PreparedScene. Throws Error naming the
/// argument (e.g. "passes[1].opacity_threshold"); calls `warn` for problems
/// that do not stop the render. Nothing is modified on failure.
PreparedScene prepare_scene(std::span<const Pass> passes, const Camera& camera, int width,
                            int height, int max_image_dimension,
                            const std::function<void(Warning)>& warn);

}  // namespace volren::detail
