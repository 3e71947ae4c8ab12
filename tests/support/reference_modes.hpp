// An independent float64 evaluation of the rendering modes (docs/modes.md), used as ground truth
// by tests/test_modes.cpp. Like reference.hpp it shares no code with src/core/: its own sampling
// along the ray, its own trilinear fetch, mask evaluation and SPEC §5 reflected light, in double.
// Composite passes are handed to reference_render().
#pragma once

#include <span>
#include <vector>

#include "volren/camera.hpp"
#include "volren/pass.hpp"

namespace volren::test {

/// Renders `passes` (summed, each in its Pass::mode) as H*W*4 doubles, row 0 first. When
/// `iso_t` is given it receives per pixel the ray parameter t of the last isosurface pass's hit
/// (world units from the eye along the unit direction), NaN where that pass's ray found none.
/// When `iso_margin` is given it receives per pixel the smallest |u_k - iso_level| over that
/// pass's samples (how close a sample came to deciding hit or miss the other way).
std::vector<double> reference_render_modes(std::span<const Pass> passes, const Camera& camera,
                                           int width, int height,
                                           std::vector<double>* iso_t = nullptr,
                                           std::vector<double>* iso_margin = nullptr);

}  // namespace volren::test
