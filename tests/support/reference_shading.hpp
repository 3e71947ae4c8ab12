// An independent float64 evaluation of the shading models (docs/shading.md), used as ground truth
// by tests/test_shading.cpp. It shares no code with src/core/: its own march along the ray, its
// own central differences and its own models, in double; trilinear samples and the default step
// come from reference.hpp (reference_sample, reference_default_step).
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/pass.hpp"

namespace volren::test {

/// Renders composite `passes` (summed) with each pass's Pass::shading, as H*W*4 doubles, row 0
/// first. Passes may use E, A, Rf, the factors, C, the step, element_size, lights, the
/// illumination table, either gradient form and Pass::shading; masks, precomputed gradients,
/// clipping, transfer functions and other modes are not evaluated (a test must not use them).
std::vector<double> reference_render_shading(std::span<const Pass> passes, const Camera& camera,
                                             int width, int height);

}  // namespace volren::test
